//! A run is a Send-able unit of work; runs on threads share nothing
//! mutable and give the same trees.

use prospect_designators::{Designator, Kind, Solutions};
use prospect_plan_core::{Program, Report, TaskTree};

use crate::fixtures::{Log, mv, program, statuses};

fn assert_send_sync<T: Send + Sync>() {}
fn assert_send<T: Send>() {}

#[test]
fn the_unit_of_work_is_send() {
    assert_send_sync::<Program<Log>>();
    assert_send_sync::<TaskTree>();
    assert_send_sync::<Designator>();
    assert_send::<Report<Log>>();
}

#[test]
fn parallel_runs_are_independent_and_deterministic() {
    let p = program(|plans, rules| {
        plans.register_action(
            "walking",
            |ctx: prospect_plan_core::Ctx<Log>, d: Designator| async move {
                let n = d.get("steps").and_then(|v| v.as_int()).unwrap_or(1);
                for i in 0..n {
                    ctx.perform(mv(&format!("step-{i}"), 0.5)).await?;
                }
                Ok(None)
            },
        );
        rules.register(Kind::Action, "walking", |d: &Designator, _: &mut Log| {
            Solutions::once(d.clone().with("steps", 3))
        });
    });
    let handles: Vec<_> = (0..4)
        .map(|i| {
            let p = p.clone();
            std::thread::spawn(move || {
                p.perform(vec![format!("run {i}")], Designator::action("walking"))
                    .unwrap()
            })
        })
        .collect();
    let reports: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    for (i, r) in reports.iter().enumerate() {
        assert_eq!(r.state[0], format!("run {i}"));
        assert_eq!(r.state.len(), 4);
        assert_eq!(statuses(&r.tree), statuses(&reports[0].tree));
        assert_eq!(r.end.sim, reports[0].end.sim);
    }
}

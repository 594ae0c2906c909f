//! pursue: the first branch to finish wins; the others evaporate.

use prospect_plan_core::{FailureClass, RunConfig, pursue};

use crate::fixtures::{Log, mv, mv_fail, program, statuses};

#[test]
fn first_success_wins() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            pursue([
                ctx.perform(mv("monitor", 10.0)),
                ctx.perform(mv("action", 2.0)),
            ])
            .await
        })
        .unwrap();
    assert!(r.outcome.is_ok());
    assert_eq!(
        statuses(&r.tree),
        ["/ succeeded", "moving evaporated", "moving#2 succeeded"]
    );
    assert_eq!(r.end.sim.as_secs_f64(), 2.0);
    assert_eq!(r.state, ["action done"]);
}

#[test]
fn first_failure_also_wins() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            pursue([
                ctx.perform(mv("action", 5.0)),
                ctx.perform(mv_fail("monitor", 1.0, "ptu-goal-unreachable")),
            ])
            .await
        })
        .unwrap();
    assert_eq!(
        r.outcome.unwrap_err().class,
        FailureClass::PtuGoalUnreachable
    );
    assert_eq!(
        statuses(&r.tree),
        ["/ failed", "moving evaporated", "moving#2 failed"]
    );
}

#[test]
fn pursue_of_nothing_fails() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            let none: Vec<std::pin::Pin<Box<dyn std::future::Future<Output = _>>>> = Vec::new();
            let _ = &ctx;
            pursue::<Option<prospect_designators::Value>, _>(none).await
        })
        .unwrap();
    assert_eq!(r.outcome.unwrap_err().class, FailureClass::Simple);
}

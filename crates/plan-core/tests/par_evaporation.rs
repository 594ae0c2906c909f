//! par: all must succeed; the first failure evaporates the siblings.

use prospect_plan_core::{FailureClass, RunConfig, Status, par};

use crate::fixtures::{Log, mv, mv_fail, program, span, statuses};

#[test]
fn branches_wait_together_and_all_succeed() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            par([ctx.perform(mv("slow", 3.0)), ctx.perform(mv("fast", 1.0))]).await
        })
        .unwrap();
    assert_eq!(r.outcome.unwrap().len(), 2);
    assert_eq!(
        r.state,
        ["fast done", "slow done"],
        "finishing order follows simulated time"
    );
    assert_eq!(
        r.end.sim.as_secs_f64(),
        3.0,
        "par takes as long as its longest branch"
    );
    assert_eq!(span(&r.tree, "moving"), (0.0, Some(3.0)));
    assert_eq!(span(&r.tree, "moving#2"), (0.0, Some(1.0)));
}

#[test]
fn first_failure_evaporates_the_running_siblings() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            par([
                ctx.perform(mv("long", 5.0)),
                ctx.perform(mv_fail("breaks", 2.0, "gripper-closed-completely")),
                ctx.perform(mv("short", 1.0)),
            ])
            .await
        })
        .unwrap();
    let f = r.outcome.unwrap_err();
    assert_eq!(f.class, FailureClass::GripperClosedCompletely);
    assert!(f.is_a(FailureClass::Manipulation));
    assert_eq!(
        statuses(&r.tree),
        [
            "/ failed",
            "moving evaporated",
            "moving#2 failed",
            "moving#3 succeeded"
        ]
    );
    assert_eq!(
        span(&r.tree, "moving"),
        (0.0, Some(2.0)),
        "evaporated when the sibling failed"
    );
    assert_eq!(
        r.end.sim.as_secs_f64(),
        2.0,
        "the evaporated branch's timer is gone"
    );
    assert_eq!(r.state, ["short done"]);
}

#[test]
fn evaporation_reaches_nested_tasks() {
    let r = program(|plans, _| {
        plans.register_action(
            "nested",
            |ctx: prospect_plan_core::Ctx<Log>, _d| async move {
                ctx.perform(mv("inner-1", 1.0)).await?;
                ctx.perform(mv("inner-2", 10.0)).await?;
                Ok(None)
            },
        );
    })
    .run(Log::new(), RunConfig::default(), |ctx| async move {
        par([
            ctx.perform(prospect_designators::Designator::action("nested")),
            ctx.perform(mv_fail("bad", 4.0, "navigation-goal-not-reached")),
        ])
        .await
    })
    .unwrap();
    assert_eq!(
        statuses(&r.tree),
        [
            "/ failed",
            "nested evaporated",
            "nested/moving succeeded",
            "moving failed",
            "nested/moving#2 evaporated"
        ]
    );
    let n = r.tree.find(&"nested/moving#2".into()).unwrap();
    assert_eq!(n.status, Status::Evaporated);
    assert_eq!(n.ended.unwrap().sim.as_secs_f64(), 4.0);
}

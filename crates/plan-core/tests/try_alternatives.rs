//! try_in_order and try_all: alternatives until one succeeds; a composite
//! failure when all fail.

use prospect_plan_core::{FailureClass, RunConfig, seq, try_all, try_in_order};

use crate::fixtures::{Log, mv, mv_fail, program, statuses};

#[test]
fn try_in_order_stops_at_the_first_success() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            try_in_order([
                ctx.perform(mv_fail("left", 1.0, "manipulation-pose-unreachable")),
                ctx.perform(mv("right", 1.0)),
                ctx.perform(mv("never", 1.0)),
            ])
            .await
        })
        .unwrap();
    assert!(r.outcome.is_ok());
    assert_eq!(
        statuses(&r.tree),
        ["/ succeeded", "moving failed", "moving#2 succeeded"]
    );
    assert_eq!(r.end.sim.as_secs_f64(), 2.0);
}

#[test]
fn try_in_order_composes_all_failures() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            try_in_order([
                ctx.perform(mv_fail("a", 1.0, "manipulation-pose-unreachable")),
                ctx.perform(mv_fail("b", 1.0, "manipulation-goal-in-collision")),
            ])
            .await
        })
        .unwrap();
    let f = r.outcome.unwrap_err();
    assert_eq!(f.class, FailureClass::Composite);
    let classes: Vec<_> = f.causes.iter().map(|c| c.class).collect();
    assert_eq!(
        classes,
        [
            FailureClass::ManipulationPoseUnreachable,
            FailureClass::ManipulationGoalInCollision
        ]
    );
}

#[test]
fn try_all_takes_the_first_success_and_evaporates_the_rest() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            try_all([
                ctx.perform(mv_fail("quick-fail", 0.5, "perception-object-not-found")),
                ctx.perform(mv("slow", 4.0)),
                ctx.perform(mv("fast", 2.0)),
            ])
            .await
        })
        .unwrap();
    assert!(r.outcome.is_ok());
    assert_eq!(
        statuses(&r.tree),
        [
            "/ succeeded",
            "moving failed",
            "moving#2 evaporated",
            "moving#3 succeeded"
        ]
    );
    assert_eq!(r.end.sim.as_secs_f64(), 2.0);
}

#[test]
fn try_all_fails_when_all_fail() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            try_all([
                ctx.perform(mv_fail("a", 2.0, "perception-object-not-found")),
                ctx.perform(mv_fail("b", 1.0, "ptu-goal-unreachable")),
            ])
            .await
        })
        .unwrap();
    let f = r.outcome.unwrap_err();
    assert_eq!(f.class, FailureClass::Composite);
    assert_eq!(f.causes.len(), 2);
    assert_eq!(
        f.causes[0].class,
        FailureClass::PerceptionObjectNotFound,
        "in alternative order"
    );
}

#[test]
fn seq_stops_at_the_first_failure() {
    let r = program(|_, _| {})
        .run(Log::new(), RunConfig::default(), |ctx| async move {
            seq([
                ctx.perform(mv("a", 1.0)),
                ctx.perform(mv_fail("b", 1.0, "navigation-pose-unreachable")),
                ctx.perform(mv("c", 1.0)),
            ])
            .await
        })
        .unwrap();
    assert_eq!(
        r.outcome.unwrap_err().class,
        FailureClass::NavigationPoseUnreachable
    );
    assert_eq!(
        statuses(&r.tree),
        ["/ failed", "moving succeeded", "moving#2 failed"]
    );
}

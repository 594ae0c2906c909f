//! The task tree as JSON (round trip) and as indented text.

use prospect_designators::Designator;
use prospect_plan_core::{Ctx, PlanResult, TaskTree};

use crate::fixtures::{Log, mv, mv_fail, program};

async fn demo(ctx: Ctx<Log>, _d: Designator) -> PlanResult {
    let _ = ctx
        .perform(mv_fail("a", 1.0, "navigation-goal-in-collision"))
        .await;
    ctx.perform(mv("b", 0.5)).await
}

fn tree() -> TaskTree {
    program(|plans, _| plans.register_action("demo", demo))
        .perform(Log::new(), Designator::action("demo"))
        .unwrap()
        .tree
}

#[test]
fn json_round_trips() {
    let t = tree();
    let json = serde_json::to_string_pretty(&t).unwrap();
    assert!(json.contains("\"status\": \"failed\""));
    assert!(json.contains("\"class\": \"navigation-goal-in-collision\""));
    let back: TaskTree = serde_json::from_str(&json).unwrap();
    assert_eq!(back, t);
}

#[test]
fn text_is_an_indented_tree() {
    assert_eq!(
        tree().to_text(),
        "top-level  succeeded  0.000–1.500 s\n\
         \x20 demo  succeeded  0.000–1.500 s  (an action (type demo))\n\
         \x20   moving  failed  0.000–1.000 s  (a motion (type moving) (name a) (seconds 1.0) (fail navigation-goal-in-collision))  ! navigation-goal-in-collision: a scripted\n\
         \x20   moving#2  succeeded  1.000–1.500 s  (a motion (type moving) (name b) (seconds 0.5))\n"
    );
}

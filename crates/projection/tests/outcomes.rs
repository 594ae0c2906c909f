//! Each way a rollout can end, as recorded and serialized.

use prospect_designators::Designator;
use prospect_plan_core::{FailureClass, TaskTree};
use prospect_projection::{ProjectionOptions, RolloutOutcome, project};

use crate::fixtures::{Fork, belief, cost_x, fetch, fetch_designator, program, read_x};

#[test]
fn failures_and_authoring_errors_are_told_apart() {
    let program = program();
    let belief = belief(2);
    let record = project(
        &program,
        &ProjectionOptions {
            batch: 4,
            max_rollouts: 4,
            ..Default::default()
        },
        21,
        |id| Fork {
            blocked_below: if id.index == 0 { 100.0 } else { -1.0 },
            ..Fork::for_rollout(&belief, id)
        },
        |ctx, id| {
            let d = match id.index {
                2 => Designator::action("flying"),
                _ => fetch_designator(None),
            };
            async move { ctx.perform(d).await }
        },
        read_x,
        cost_x,
    );
    let r = &record.rollouts;
    // Blocked everywhere: failed after two relocations, with the escalated
    // failure and the three navigation failures counted.
    let RolloutOutcome::Failed { failure } = &r[0].outcome else {
        panic!("{}", r[0].outcome);
    };
    assert_eq!(failure.class, FailureClass::ObjectUnfetchable);
    assert_eq!(
        r[0].failures
            .count_is_a(FailureClass::NavigationGoalInCollision),
        3
    );
    assert_eq!(r[0].sim_time.as_secs_f64(), 3.0);
    assert!(r[0].tree.is_some());
    assert!(matches!(
        r[2].outcome,
        RolloutOutcome::AuthoringError { ref message } if message.contains("flying")
    ));
    for (i, rollout) in r.iter().enumerate() {
        assert_eq!(rollout.index, i);
        assert_eq!(rollout.seed, prospect_plan_core::derive_seed(21, i as u64));
    }
    let names: Vec<&str> = r.iter().map(|r| r.outcome.name()).collect();
    assert_eq!(
        names,
        ["failed", "succeeded", "authoring-error", "succeeded"]
    );
}

#[test]
fn a_successful_segment_without_parameters_is_not_chosen() {
    let program = program();
    let belief = belief(0);
    let record = project(
        &program,
        &ProjectionOptions {
            batch: 2,
            max_rollouts: 2,
            ..Default::default()
        },
        4,
        |id| Fork {
            blocked_below: -1.0,
            ..Fork::for_rollout(&belief, id)
        },
        fetch,
        |_tree: &TaskTree| None::<f64>,
        cost_x,
    );
    assert!(
        record
            .rollouts
            .iter()
            .all(|r| r.outcome == RolloutOutcome::NoParameters && r.tree.is_some())
    );
    assert_eq!(record.chosen, None);
}

#[test]
fn the_record_serializes_without_trees() {
    let program = program();
    let belief = belief(0);
    let record = project(
        &program,
        &ProjectionOptions {
            batch: 2,
            max_rollouts: 2,
            ..Default::default()
        },
        4,
        |id| Fork {
            blocked_below: if id.index == 0 { 100.0 } else { -1.0 },
            ..Fork::for_rollout(&belief, id)
        },
        fetch,
        read_x,
        cost_x,
    );
    let json = serde_json::to_value(&record).unwrap();
    let rollouts = json["rollouts"].as_array().unwrap();
    assert_eq!(rollouts[0]["outcome"], "failed");
    assert_eq!(rollouts[0]["failure"]["class"], "object-unfetchable");
    assert_eq!(
        rollouts[0]["failure"]["causes"][0]["class"],
        "navigation-goal-in-collision"
    );
    assert_eq!(rollouts[1]["outcome"], "succeeded");
    assert!(rollouts[1]["parameters"].is_number());
    assert!(rollouts[1].get("tree").is_none());
    assert_eq!(json["chosen"], 1);
    assert_eq!(json["ranked"], serde_json::json!([1]));
}

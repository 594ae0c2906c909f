//! When no rollout succeeds, `with_projected_task_tree` runs the segment
//! with nothing bound, and the plan's own failure handling applies.

use prospect_designators::Designator;
use prospect_plan_core::{Ctx, PlanResult, Program, RunConfig, Status, StatusCounts};
use prospect_projection::{Binding, ProjectionOptions, RolloutId, with_projected_task_tree};

use crate::fixtures::{self, Fork, belief, cost_x, fetch_designator, read_x};

async fn segment(ctx: Ctx<Fork>, binding: Binding<f64>) -> PlanResult {
    if !binding.is_projection() {
        // Execution samples from x = 0.
        ctx.with(|f| f.seed = 0);
        assert!(binding.ranked().is_empty(), "{binding:?}");
    }
    ctx.perform(fetch_designator(binding.best().copied())).await
}

async fn transporting(ctx: Ctx<Fork>, _d: Designator) -> PlanResult {
    let (result, record) = with_projected_task_tree(
        &ctx,
        &ProjectionOptions {
            batch: 2,
            max_rollouts: 4,
            ..Default::default()
        },
        8,
        // A pessimistic belief: every location blocked.
        |now: &Fork| {
            let belief = Fork {
                blocked_below: 100.0,
                ..now.clone()
            };
            move |id: RolloutId| Fork::for_rollout(&belief, id)
        },
        segment,
        read_x,
        cost_x,
    )
    .await;
    let indices: Vec<usize> = record.rollouts.iter().map(|r| r.index).collect();
    assert_eq!(indices, [0, 1, 2, 3]);
    assert_eq!(record.chosen, None);
    assert!(record.rollouts.iter().all(|r| !r.outcome.is_success()));
    result
}

#[test]
fn no_success_runs_the_segment_unbound_and_it_recovers() {
    let mut plans = fixtures::plans();
    plans.register_action("transporting", transporting);
    let program = Program::new(plans, fixtures::rules());
    let counts = StatusCounts::default();
    let report = program
        .perform_with(
            belief(10),
            Designator::action("transporting"),
            RunConfig {
                observer: Some(Box::new(counts.clone())),
                ..Default::default()
            },
        )
        .unwrap();
    assert!(report.outcome.is_ok(), "{}", report.tree);
    // Reality is better than the belief: sampling from x = 0, the plan
    // relocated five times and succeeded at x = 5.
    assert_eq!(counts.count_named("navigating", Status::Failed), 5);
    assert_eq!(counts.count_named("navigating", Status::Succeeded), 1);
    assert_eq!(
        counts.count("transporting/with-projected-task-tree", Status::Succeeded),
        1
    );
}

#[test]
fn the_segment_failure_fails_the_task_and_comes_back() {
    let mut plans = fixtures::plans();
    plans.register_action("transporting", transporting);
    let program = Program::new(plans, fixtures::rules());
    // Reality blocks everything too, and allows two relocations.
    let report = program
        .perform(
            Fork {
                blocked_below: 100.0,
                ..belief(2)
            },
            Designator::action("transporting"),
        )
        .unwrap();
    let failure = report.outcome.unwrap_err();
    assert_eq!(
        failure.class,
        prospect_plan_core::FailureClass::ObjectUnfetchable
    );
    let task = report
        .tree
        .find(&"transporting/with-projected-task-tree".into())
        .unwrap();
    assert_eq!(task.status, Status::Failed);
}

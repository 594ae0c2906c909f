//! A plan projects a segment of itself with `with_projected_task_tree`,
//! then executes it with the best parameters: the real run succeeds first
//! time. (plan-core's `projection_in_a_plan` test builds the same by hand
//! with threads.)

use prospect_designators::Designator;
use prospect_plan_core::{Ctx, PlanResult, Program, RunConfig, Status, StatusCounts};
use prospect_projection::{Binding, ProjectionOptions, with_projected_task_tree};

use crate::fixtures::{self, Fork, belief, cost_x, fetch_designator, read_x};

/// The segment: fetching, the location bound in execution.
async fn segment(ctx: Ctx<Fork>, binding: Binding<f64>) -> PlanResult {
    ctx.perform(fetch_designator(binding.best().copied())).await
}

async fn transporting(ctx: Ctx<Fork>, _d: Designator) -> PlanResult {
    let (result, record) = with_projected_task_tree(
        &ctx,
        &ProjectionOptions::default(),
        17,
        |now: &Fork| {
            let belief = now.clone();
            move |id| Fork::for_rollout(&belief, id)
        },
        segment,
        read_x,
        cost_x,
    )
    .await;
    // The cheapest free location of the rollouts is x = 5.
    assert_eq!(record.best(), Some(&5.0));
    assert!(record.ranked_parameters().all(|&x| x >= 5.0));
    result
}

/// The fixture's program plus `transporting`.
pub fn program() -> Program<Fork> {
    let mut plans = fixtures::plans();
    plans.register_action("transporting", transporting);
    Program::new(plans, fixtures::rules())
}

#[test]
fn projected_parameters_make_the_real_run_succeed_first_time() {
    let counts = StatusCounts::default();
    let report = program()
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
    // The real run navigates once, with the projected location.
    assert_eq!(counts.count_named("navigating", Status::Failed), 0);
    assert_eq!(counts.count_named("navigating", Status::Succeeded), 1);
    let nav = report
        .tree
        .find(&"transporting/with-projected-task-tree/fetching/navigating".into())
        .unwrap();
    let x = nav
        .designator()
        .unwrap()
        .get_designator("location")
        .unwrap()
        .get_number("x");
    assert_eq!(x, Some(5.0));
}

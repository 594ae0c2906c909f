//! The paper's `with-projected-task-tree` as a plan combinator.

use std::cell::Cell;
use std::future::Future;
use std::rc::Rc;

use prospect_plan_core::{Ctx, PlanResult, TaskTree};

use crate::{
    Binding, ProjectionOptions, ProjectionRecord, Rollout, RolloutId, RolloutStart, project,
};

/// The name of the task that [`with_projected_task_tree`] records.
pub const WITH_PROJECTED_TASK_TREE: &str = "with-projected-task-tree";

/// The paper's `with-projected-task-tree`: projects `segment` from the
/// current state, then runs it for real with the best parameters.
///
/// In the caller's task tree it records a task `with-projected-task-tree`,
/// and within it:
///
/// 1. `forks(&state)` is called with the run's current state (the
///    belief) and returns the fork function of the rollouts (see
///    [`project`]): take what the rollouts need from the state, e.g. a fork
///    of the belief world, and build each rollout's state from it;
/// 2. the projection ([`project`] with the program of `ctx`, `options`,
///    `seed`, `read` and `cost`) runs `segment` once per rollout with
///    [`Binding::Rollout`];
/// 3. `segment` runs on `ctx`'s backend (the caller's run) with
///    [`Binding::Chosen`]: the successful rollouts' parameters, cheapest
///    first, for the segment to bind into its designators. If no rollout
///    succeeded the list is empty and the segment chooses for itself, so the
///    plan's own failure handling applies as without projection.
///
/// Returns the result of the executed segment (the task fails with it) and
/// the projection's record. The projection takes no simulated time.
///
/// ```
/// use prospect_designators::{Designator, Kind, Rules, Solutions};
/// use prospect_plan_core::{
///     Ctx, Failure, FailureClass, PlanResult, Plans, Program, Status, StatusCounts, RunConfig,
/// };
/// use prospect_projection::{Binding, ProjectionOptions, with_projected_task_tree};
///
/// /// The state: where the shelf ends (base x below it collides), and the
/// /// seed from which the location rule samples.
/// #[derive(Clone)]
/// struct Robot { blocked_below: f64, seed: u64 }
///
/// async fn navigating(ctx: Ctx<Robot>, d: Designator) -> PlanResult {
///     let x = d.get_number("x").unwrap_or(0.0);
///     if x < ctx.with(|r| r.blocked_below) {
///         return Err(Failure::new(FailureClass::NavigationGoalInCollision, "shelf"));
///     }
///     Ok(None)
/// }
///
/// /// The segment: navigate to a sampled x, or to the bound one.
/// async fn segment(ctx: Ctx<Robot>, binding: Binding<f64>) -> PlanResult {
///     let mut goal = Designator::action("navigating");
///     if let Some(&x) = binding.best() {
///         goal = goal.with("x", x);
///     }
///     for _ in 0..3 {
///         if ctx.perform(goal.clone()).await.is_ok() {
///             return Ok(None);
///         }
///     }
///     Err(Failure::new(FailureClass::NavigationHighLevel, "gave up"))
/// }
///
/// async fn top(ctx: Ctx<Robot>, _d: Designator) -> PlanResult {
///     let (result, record) = with_projected_task_tree(
///         &ctx,
///         &ProjectionOptions::default(),
///         42,
///         |now: &Robot| {
///             let belief = now.clone();
///             move |id| Robot { seed: id.seed, ..belief.clone() }
///         },
///         segment,
///         |tree| {
///             let nav = tree.nodes().iter().rfind(|n| n.name == "navigating")?;
///             (nav.status == Status::Succeeded).then(|| nav.designator()?.get_number("x"))?
///         },
///         |rollout| rollout.parameters.unwrap_or(f64::INFINITY),
///     )
///     .await;
///     assert!(record.best().is_some_and(|&x| x >= 5.0));
///     result
/// }
///
/// let mut plans = Plans::default();
/// plans.register_action("navigating", navigating);
/// plans.register_action("top", top);
/// let mut rules: Rules<Robot> = Rules::default();
/// rules.register(Kind::Action, "navigating", |d: &Designator, r: &mut Robot| {
///     if d.get_number("x").is_some() {
///         return Solutions::once(d.clone()); // bound by projection
///     }
///     Solutions::once(d.clone().with("x", (r.seed % 10) as f64)) // sampled
/// });
/// let counts = StatusCounts::default();
/// let config = RunConfig { observer: Some(Box::new(counts.clone())), ..Default::default() };
/// let report = Program::new(plans, rules)
///     .perform_with(Robot { blocked_below: 5.0, seed: 0 }, Designator::action("top"), config)
///     .unwrap();
/// assert!(report.outcome.is_ok());
/// // Executed with the projected x: one navigation, no failure.
/// assert_eq!(counts.count("top/with-projected-task-tree/navigating", Status::Succeeded), 1);
/// assert_eq!(counts.count_named("navigating", Status::Failed), 0);
/// ```
pub async fn with_projected_task_tree<S, P, Forks, Fork, R, Seg, Fut, Read, Cost>(
    ctx: &Ctx<S>,
    options: &ProjectionOptions,
    seed: u64,
    forks: Forks,
    segment: Seg,
    read: Read,
    cost: Cost,
) -> (PlanResult, ProjectionRecord<P>)
where
    S: 'static,
    P: Clone + Send + 'static,
    Forks: FnOnce(&S) -> Fork + 'static,
    Fork: Fn(RolloutId) -> R + Sync,
    R: Into<RolloutStart<S>>,
    Seg: Fn(Ctx<S>, Binding<P>) -> Fut + Sync + 'static,
    Fut: Future<Output = PlanResult> + 'static,
    Read: Fn(&TaskTree) -> Option<P> + Sync + 'static,
    Cost: Fn(&Rollout<P>) -> f64 + 'static,
{
    let options = options.clone();
    let slot: Rc<Cell<Option<ProjectionRecord<P>>>> = Rc::default();
    let result = ctx
        .task(WITH_PROJECTED_TASK_TREE, {
            let slot = slot.clone();
            move |ctx| async move {
                let fork = ctx.with(|state| forks(state));
                let record = project(
                    &ctx.program(),
                    &options,
                    seed,
                    fork,
                    |rollout_ctx, id| segment(rollout_ctx, Binding::Rollout(id)),
                    read,
                    cost,
                );
                let chosen = Binding::Chosen(record.ranked_parameters().cloned().collect());
                slot.set(Some(record));
                segment(ctx, chosen).await
            }
        })
        .await;
    (result, slot.take().unwrap_or_default())
}

//! `project`: run a plan segment in rollouts on forks of the belief, read
//! their parameters back, rank them by cost.

use std::any::Any;
use std::future::Future;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::{Duration, Instant};

use prospect_introspect::FailureStats;
use prospect_plan_core::{Ctx, PlanResult, Program, SimTime, TaskTree, derive_seed};
use rayon::prelude::*;

use crate::{
    ProjectionOptions, ProjectionRecord, Rollout, RolloutId, RolloutOutcome, RolloutStart,
};

/// Projects a plan segment: runs `body` in rollouts of `program`, each on
/// its own fork of the belief, reads the parameters of every successful
/// rollout from its task tree with `read`, prices them with `cost` and
/// ranks them.
///
/// - `fork(id)` makes rollout `id`'s state (and, as a
///   [`RolloutStart`], its run configuration, e.g. a recorder); it runs on
///   the worker thread that runs the rollout, so the state need not be
///   `Send`.
/// - `body(ctx, id)` is the segment, called once per rollout on its
///   [`Ctx`]; its failure handling is the plan's own.
/// - `read(tree)` extracts the parameters from the task tree of a rollout
///   whose segment succeeded (introspection: the paper's
///   `successful_fetch_and_deliver_params`); `None` makes the rollout
///   [`NoParameters`](RolloutOutcome::NoParameters).
/// - `cost(rollout)` prices a rollout whose parameters were read (its
///   `parameters` is `Some`), lower is better; NaN or a panic makes it
///   [`CostFailed`](RolloutOutcome::CostFailed), with the reason.
///
/// Rollouts run in batches of [`ProjectionOptions::batch`], in parallel on
/// rayon (see [`ProjectionOptions::pool`]), until a batch has a success or
/// [`ProjectionOptions::max_rollouts`] have run, and, with a deadline, while
/// there is time (the first batch always runs). Every rollout is a pure
/// function of its index: it gets [`derive_seed`]`(seed, index)`, and the
/// record lists the rollouts by index, so without a deadline the record
/// (outcomes, parameters, costs, choice) is the same on any number of
/// threads. A rollout that panics is recorded as
/// [`Panicked`](RolloutOutcome::Panicked); the others go on.
///
/// ```
/// use prospect_designators::{Designator, Kind, Rules, Solutions};
/// use prospect_plan_core::{Ctx, Failure, FailureClass, PlanResult, Plans, Program, Status};
/// use prospect_projection::{ProjectionOptions, RolloutOutcome, project};
///
/// /// A rollout's state: the rules sample a shelf height from its seed.
/// struct Fork { seed: u64 }
///
/// async fn reaching(_ctx: Ctx<Fork>, d: Designator) -> PlanResult {
///     match d.get_number("height") {
///         Some(h) if h <= 1.5 => Ok(None),
///         _ => Err(Failure::new(FailureClass::ManipulationPoseUnreachable, "too high")),
///     }
/// }
///
/// let mut plans = Plans::default();
/// plans.register_action("reaching", reaching);
/// let mut rules: Rules<Fork> = Rules::default();
/// rules.register(Kind::Action, "reaching", |d: &Designator, f: &mut Fork| {
///     Solutions::once(d.clone().with("height", (f.seed % 4) as f64 * 0.5 + 0.5))
/// });
/// let program = Program::new(plans, rules);
///
/// let record = project(
///     &program,
///     &ProjectionOptions { batch: 4, max_rollouts: 4, ..Default::default() },
///     7,
///     |id| Fork { seed: id.seed },
///     |ctx, _id| async move { ctx.perform(Designator::action("reaching")).await },
///     |tree| {
///         let task = tree.nodes().iter().find(|n| n.name == "reaching")?;
///         (task.status == Status::Succeeded).then(|| task.designator()?.get_number("height"))?
///     },
///     |rollout| rollout.parameters.unwrap_or(f64::INFINITY),
/// );
/// assert_eq!(record.rollouts.len(), 4);
/// for r in &record.rollouts {
///     // Heights up to 1.5 m succeed; the cost is the height.
///     assert_eq!(r.outcome.is_success(), r.parameters.is_some());
///     assert_eq!(r.cost, r.parameters);
/// }
/// if let Some(best) = record.best() {
///     assert!(record.ranked_parameters().all(|h| h >= best));
/// }
/// ```
pub fn project<S, P, Fork, R, Body, Fut, Read, Cost>(
    program: &Program<S>,
    options: &ProjectionOptions,
    seed: u64,
    fork: Fork,
    body: Body,
    read: Read,
    cost: Cost,
) -> ProjectionRecord<P>
where
    S: 'static,
    P: Send,
    Fork: Fn(RolloutId) -> R + Sync,
    R: Into<RolloutStart<S>>,
    Body: Fn(Ctx<S>, RolloutId) -> Fut + Sync,
    Fut: Future<Output = PlanResult>,
    Read: Fn(&TaskTree) -> Option<P> + Sync,
    Cost: Fn(&Rollout<P>) -> f64,
{
    let start = Instant::now();
    let deadline = options.deadline.and_then(|d| start.checked_add(d));
    let late = || deadline.is_some_and(|d| Instant::now() >= d);
    let batch = options.batch.max(1);
    let limit = options.max_rollouts.max(1);
    let segment = Segment {
        program,
        fork: &fork,
        body: &body,
        read: &read,
        start,
    };
    let mut rollouts: Vec<Rollout<P>> = Vec::new();
    let mut ranked = Vec::new();
    while rollouts.len() < limit && ranked.is_empty() && (rollouts.is_empty() || !late()) {
        let first = rollouts.len();
        let indices = first..first + batch.min(limit - first);
        let must_run = first == 0;
        let run = |index: usize| {
            let id = RolloutId {
                index,
                seed: derive_seed(seed, index as u64),
                deadline,
            };
            if !must_run && late() {
                let mut skipped = Rollout::without_run(id, RolloutOutcome::NotRun);
                skipped.wall_start_ms = millis(start.elapsed());
                return skipped;
            }
            segment.run(id)
        };
        let work = || {
            indices
                .into_par_iter()
                .with_max_len(1)
                .map(run)
                .collect::<Vec<_>>()
        };
        let done = match &options.pool {
            Some(pool) => pool.install(work),
            None => work(),
        };
        for mut r in done {
            price(&mut r, &cost);
            rollouts.push(r);
        }
        ranked = rank(&rollouts);
    }
    ProjectionRecord {
        chosen: ranked.first().copied(),
        ranked,
        rollouts,
        wall_ms: millis(start.elapsed()),
    }
}

/// What every rollout of one projection shares.
struct Segment<'a, S, Fork, Body, Read> {
    program: &'a Program<S>,
    fork: &'a Fork,
    body: &'a Body,
    read: &'a Read,
    start: Instant,
}

/// How the run of a rollout ended, before its parameters are read.
enum Ran {
    Finished {
        outcome: PlanResult,
        tree: TaskTree,
        sim_time: SimTime,
    },
    AuthoringError(String),
}

impl<S, Fork, Body, Read> Segment<'_, S, Fork, Body, Read> {
    /// Rollout `id`: fork, run, read, each isolated from panics.
    fn run<P, R, Fut>(&self, id: RolloutId) -> Rollout<P>
    where
        S: 'static,
        Fork: Fn(RolloutId) -> R,
        R: Into<RolloutStart<S>>,
        Body: Fn(Ctx<S>, RolloutId) -> Fut,
        Fut: Future<Output = PlanResult>,
        Read: Fn(&TaskTree) -> Option<P>,
    {
        let began = Instant::now();
        let ran = catch_unwind(AssertUnwindSafe(|| {
            let RolloutStart { state, config } = (self.fork)(id).into();
            match self.program.run(state, config, |ctx| (self.body)(ctx, id)) {
                Ok(report) => Ran::Finished {
                    outcome: report.outcome,
                    tree: report.tree,
                    sim_time: report.end.sim,
                },
                Err(e) => Ran::AuthoringError(e.to_string()),
            }
        }));
        let mut rollout = match ran {
            Err(cause) => Rollout::without_run(
                id,
                RolloutOutcome::Panicked {
                    message: panic_message(&*cause),
                },
            ),
            Ok(Ran::AuthoringError(message)) => {
                Rollout::without_run(id, RolloutOutcome::AuthoringError { message })
            }
            Ok(Ran::Finished {
                outcome,
                tree,
                sim_time,
            }) => {
                let (outcome, parameters) = match outcome {
                    Err(failure) => (RolloutOutcome::Failed { failure }, None),
                    Ok(_) => match catch_unwind(AssertUnwindSafe(|| (self.read)(&tree))) {
                        Ok(Some(p)) => (RolloutOutcome::Succeeded, Some(p)),
                        Ok(None) => (RolloutOutcome::NoParameters, None),
                        Err(cause) => (
                            RolloutOutcome::Panicked {
                                message: format!(
                                    "the parameter reader panicked: {}",
                                    panic_message(&*cause)
                                ),
                            },
                            None,
                        ),
                    },
                };
                Rollout {
                    failures: FailureStats::from_trees([&tree]),
                    tree: Some(tree),
                    sim_time,
                    parameters,
                    ..Rollout::without_run(id, outcome)
                }
            }
        };
        rollout.wall_ms = millis(began.elapsed());
        rollout.wall_start_ms = millis(began.saturating_duration_since(self.start));
        rollout.wall_thread = rayon::current_thread_index();
        rollout
    }
}

/// Prices a succeeded rollout; NaN or a panic turns it into
/// [`RolloutOutcome::CostFailed`].
fn price<P>(rollout: &mut Rollout<P>, cost: impl Fn(&Rollout<P>) -> f64) {
    if !rollout.outcome.is_success() {
        return;
    }
    let reason = match catch_unwind(AssertUnwindSafe(|| cost(rollout))) {
        Ok(c) if !c.is_nan() => {
            rollout.cost = Some(c);
            return;
        }
        Ok(_) => "the cost function returned NaN".to_owned(),
        Err(cause) => format!("the cost function panicked: {}", panic_message(&*cause)),
    };
    rollout.outcome = RolloutOutcome::CostFailed { reason };
}

/// The succeeded rollouts' indices, cheapest first, equal costs by index.
fn rank<P>(rollouts: &[Rollout<P>]) -> Vec<usize> {
    let mut priced: Vec<(f64, usize)> = rollouts
        .iter()
        .filter(|r| r.outcome.is_success())
        .filter_map(|r| Some((r.cost?, r.index)))
        .collect();
    priced.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    priced.into_iter().map(|(_, i)| i).collect()
}

/// The message of a caught panic.
fn panic_message(cause: &(dyn Any + Send)) -> String {
    if let Some(s) = cause.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = cause.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_owned()
    }
}

fn millis(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

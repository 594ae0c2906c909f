//! One rollout of a projection: what it did and what it cost.

use prospect_introspect::FailureStats;
use prospect_plan_core::{SimTime, TaskTree};
use serde::Serialize;

use crate::{RolloutId, RolloutOutcome};

/// One rollout of a projection: the segment run once on a fork of the
/// belief, its outcome, the parameters read from its task tree and their
/// cost.
///
/// Everything but the wall-clock fields (`wall_ms`, `wall_start_ms`,
/// `wall_thread`) is a function of the projection's inputs and the rollout's
/// index. The task tree is kept for introspection but not serialized.
#[derive(Debug, Clone, Serialize)]
pub struct Rollout<P> {
    /// Its index in the projection.
    pub index: usize,
    /// Its seed ([`derive_seed`](prospect_plan_core::derive_seed) of the projection's
    /// seed and the index).
    pub seed: u64,
    /// How it ended.
    #[serde(flatten)]
    pub outcome: RolloutOutcome,
    /// The parameters the reader found, for rollouts whose segment
    /// succeeded (kept when the cost function failed on them).
    pub parameters: Option<P>,
    /// Their cost, for [`Succeeded`](RolloutOutcome::Succeeded) rollouts.
    pub cost: Option<f64>,
    /// The failures raised in its task tree, handled ones included
    /// (empty if it has no tree).
    pub failures: FailureStats,
    /// The simulated time the segment took.
    pub sim_time: SimTime,
    /// Its wall time, in milliseconds (fork, run and reader).
    pub wall_ms: f64,
    /// When it started, in milliseconds after the projection started.
    pub wall_start_ms: f64,
    /// The index of the rayon thread that ran it in its pool (`None` off
    /// any pool). Like the wall times it depends on scheduling only.
    pub wall_thread: Option<usize>,
    /// Its task tree, if the run finished (not after a panic, an authoring
    /// error, or when not run).
    #[serde(skip)]
    pub tree: Option<TaskTree>,
}

impl<P> Rollout<P> {
    /// A rollout that has no run (yet): `outcome`, no parameters, no tree,
    /// no time.
    pub(crate) fn without_run(id: RolloutId, outcome: RolloutOutcome) -> Rollout<P> {
        Rollout {
            index: id.index,
            seed: id.seed,
            outcome,
            parameters: None,
            cost: None,
            failures: FailureStats::default(),
            sim_time: SimTime::ZERO,
            wall_ms: 0.0,
            wall_start_ms: 0.0,
            wall_thread: None,
            tree: None,
        }
    }
}

/// A rollout in brief, flat, as JSON and tables show it: everything but the
/// task tree, with the outcome as one string and the failures as a count.
#[derive(Debug, Clone, Serialize)]
pub struct RolloutSummary<'a, P> {
    /// Its index in the projection.
    pub index: usize,
    /// Its seed.
    pub seed: u64,
    /// Whether it succeeded.
    pub success: bool,
    /// The parameters read from its task tree, if it succeeded.
    pub parameters: Option<&'a P>,
    /// How many failures were raised in it, handled ones included.
    pub failures: usize,
    /// `None` when it succeeded, else [`RolloutOutcome::brief`].
    pub outcome: Option<String>,
    /// Its cost, if it succeeded.
    pub cost: Option<f64>,
    /// Simulated time the segment took (seconds).
    pub sim_time_s: f64,
    /// Wall time (milliseconds).
    pub wall_ms: f64,
    /// When it started, in milliseconds after the projection started.
    pub wall_start_ms: f64,
    /// The index of the rayon thread that ran it, in its pool.
    pub wall_thread: Option<usize>,
}

impl<P> Rollout<P> {
    /// This rollout in brief.
    ///
    /// ```
    /// use prospect_projection::{ProjectionOptions, project};
    /// # use prospect_plan_core::{Plans, Program};
    /// # use prospect_designators::Rules;
    /// let program: Program<()> = Program::new(Plans::default(), Rules::default());
    /// let record = project(
    ///     &program,
    ///     &ProjectionOptions { batch: 1, max_rollouts: 1, ..Default::default() },
    ///     7,
    ///     |_| (),
    ///     |_, _| async { Ok(None) },
    ///     |_| Some(1.5_f64),
    ///     |r| r.parameters.unwrap_or(0.0),
    /// );
    /// let brief = record.rollouts[0].summary();
    /// assert!(brief.success && brief.outcome.is_none());
    /// assert_eq!(brief.parameters, Some(&1.5));
    /// assert_eq!(serde_json::to_value(&brief).unwrap()["cost"], 1.5);
    /// ```
    pub fn summary(&self) -> RolloutSummary<'_, P> {
        RolloutSummary {
            index: self.index,
            seed: self.seed,
            success: self.outcome.is_success(),
            parameters: self.parameters.as_ref(),
            failures: self.failures.total,
            outcome: self.outcome.brief(),
            cost: self.cost,
            sim_time_s: self.sim_time.as_secs_f64(),
            wall_ms: self.wall_ms,
            wall_start_ms: self.wall_start_ms,
            wall_thread: self.wall_thread,
        }
    }
}

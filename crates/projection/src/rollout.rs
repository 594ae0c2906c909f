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

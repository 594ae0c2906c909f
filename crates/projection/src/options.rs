//! How a projection runs: batch size, rollout budget, deadline and pool.

use std::sync::Arc;
use std::time::Duration;

/// How a projection runs its rollouts.
///
/// Rollouts run in batches of `batch`, in parallel; another batch follows
/// while no rollout has succeeded, up to `max_rollouts` in all, and, with a
/// `deadline`, only while there is time.
///
/// ```
/// use std::time::Duration;
/// use prospect_projection::ProjectionOptions;
///
/// // The paper's projection: one batch of four.
/// let paper = ProjectionOptions { batch: 4, max_rollouts: 4, ..Default::default() };
/// assert_eq!(paper.deadline, None);
/// // A robot that must decide within 50 ms of wall time.
/// let hurried = ProjectionOptions { deadline: Some(Duration::from_millis(50)), ..Default::default() };
/// assert_eq!((hurried.batch, hurried.max_rollouts), (4, 16));
/// ```
#[derive(Debug, Clone)]
pub struct ProjectionOptions {
    /// Rollouts per batch (0 counts as 1). Default 4, the paper's number of
    /// projection runs.
    pub batch: usize,
    /// While no rollout has succeeded, further batches run up to this many
    /// rollouts in all (0 counts as 1; the last batch is cut to fit).
    /// Default 16.
    pub max_rollouts: usize,
    /// A wall-clock budget, from the start of the projection. The first
    /// batch always runs in full, so a projection always has the answer of
    /// one batch; no later batch starts after the deadline, and a rollout of
    /// a later batch that has not started by then is recorded as
    /// [`NotRun`](crate::RolloutOutcome::NotRun). A rollout that has started
    /// runs to its end (the library cannot interrupt a plan; a domain's
    /// process modules may read [`RolloutId::deadline`](crate::RolloutId::deadline)
    /// and fail early). `None` (the default) makes the projection a
    /// function of its inputs only; with a deadline, how many batches run
    /// depends on the machine.
    pub deadline: Option<Duration>,
    /// The rayon pool that runs the rollouts. `None` (the default): the
    /// pool the caller runs in (inside `ThreadPool::install` or on a rayon
    /// worker), otherwise rayon's global pool. No result depends on it.
    pub pool: Option<Arc<rayon::ThreadPool>>,
}

impl Default for ProjectionOptions {
    fn default() -> Self {
        ProjectionOptions {
            batch: 4,
            max_rollouts: 16,
            deadline: None,
            pool: None,
        }
    }
}

//! Who a rollout is, and what it starts from.

use std::time::Instant;

use prospect_plan_core::RunConfig;

/// Who a rollout is: its index in the projection, its seed, and the
/// projection's deadline. Given to the fork and to the body of every
/// rollout, so that a domain can seed the rollout's random numbers, vary its
/// first choice by index, or give up at the deadline.
///
/// ```
/// use prospect_plan_core::derive_seed;
/// use prospect_projection::RolloutId;
/// let id = RolloutId::new(42, 3);
/// assert_eq!(id.index, 3);
/// assert_eq!(id.seed, derive_seed(42, 3));
/// assert_eq!(id.deadline, None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RolloutId {
    /// The rollout's index in the projection (0, 1, ...; batches continue
    /// the numbering).
    pub index: usize,
    /// Its seed: [`derive_seed`](prospect_plan_core::derive_seed)`(projection seed, index)`.
    pub seed: u64,
    /// When the projection wants its answer, if it has a deadline (wall
    /// clock, for process modules that want to give up then; decisions that
    /// must not depend on the machine should not read it).
    pub deadline: Option<Instant>,
}

impl RolloutId {
    /// Rollout `index` of a projection seeded with `projection_seed`, no
    /// deadline.
    pub fn new(projection_seed: u64, index: usize) -> RolloutId {
        RolloutId {
            index,
            seed: prospect_plan_core::derive_seed(projection_seed, index as u64),
            deadline: None,
        }
    }
}

/// What one rollout starts from: its state (the fork of the belief) and
/// how to run it (the root task's name and an observer, e.g. a per-rollout
/// recorder).
///
/// A fork function may return a state `S` itself (converted with
/// [`From`], default run configuration) or a `RolloutStart<S>`.
///
/// ```
/// use prospect_plan_core::RunConfig;
/// use prospect_projection::RolloutStart;
///
/// let plain: RolloutStart<u32> = 7.into();
/// assert_eq!(plain.state, 7);
/// assert_eq!(plain.config.root_name, "top-level");
/// let named = RolloutStart {
///     state: 7,
///     config: RunConfig { root_name: "projection".into(), ..Default::default() },
/// };
/// assert_eq!(named.config.root_name, "projection");
/// ```
#[derive(Debug)]
pub struct RolloutStart<S> {
    /// The rollout's state.
    pub state: S,
    /// How to run it.
    pub config: RunConfig,
}

impl<S> From<S> for RolloutStart<S> {
    fn from(state: S) -> Self {
        RolloutStart {
            state,
            config: RunConfig::default(),
        }
    }
}

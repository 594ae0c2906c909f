//! What a projection did: every rollout, the ranking and the choice.

use serde::Serialize;

use crate::Rollout;

/// What one projection did: every rollout in index order, the successful
/// ones ranked by cost, and the chosen one (the cheapest).
///
/// ```
/// use prospect_projection::ProjectionRecord;
/// let empty: ProjectionRecord<u32> = ProjectionRecord::default();
/// assert_eq!(empty.best(), None);
/// assert_eq!(empty.ranked_parameters().count(), 0);
/// ```
#[derive(Debug, Clone, Serialize)]
pub struct ProjectionRecord<P> {
    /// Every rollout that was started or skipped, by index.
    pub rollouts: Vec<Rollout<P>>,
    /// The index of the chosen rollout: the first of `ranked`.
    pub chosen: Option<usize>,
    /// The indices of the [`Succeeded`](crate::RolloutOutcome::Succeeded)
    /// rollouts, cheapest first (equal costs by index).
    pub ranked: Vec<usize>,
    /// Wall time of the whole projection, in milliseconds.
    pub wall_ms: f64,
}

impl<P> Default for ProjectionRecord<P> {
    fn default() -> Self {
        ProjectionRecord {
            rollouts: Vec::new(),
            chosen: None,
            ranked: Vec::new(),
            wall_ms: 0.0,
        }
    }
}

impl<P> ProjectionRecord<P> {
    /// The chosen rollout.
    pub fn chosen_rollout(&self) -> Option<&Rollout<P>> {
        self.chosen.and_then(|i| self.rollouts.get(i))
    }

    /// The chosen rollout's parameters: what execution binds.
    pub fn best(&self) -> Option<&P> {
        self.chosen_rollout().and_then(|r| r.parameters.as_ref())
    }

    /// The parameters of every ranked rollout, best first: the choice and
    /// its fallbacks.
    pub fn ranked_parameters(&self) -> impl Iterator<Item = &P> + '_ {
        self.ranked
            .iter()
            .filter_map(|&i| self.rollouts.get(i)?.parameters.as_ref())
    }

    /// How many rollouts succeeded.
    pub fn succeeded(&self) -> usize {
        self.ranked.len()
    }
}

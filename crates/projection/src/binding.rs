//! What a projected segment is run with: a rollout's identity in
//! projection, the chosen parameters in execution.

use crate::RolloutId;

/// What [`with_projected_task_tree`](crate::with_projected_task_tree) runs
/// its segment with: in each rollout of the projection, the rollout's
/// identity (nothing is bound; the plan's rules choose, seeded by the
/// rollout); in the execution that follows, the parameters of the
/// successful rollouts, best first, to bind into the segment's designators
/// (none if no rollout succeeded: the plan then chooses, and recovers, as
/// it would without projection).
///
/// ```
/// use prospect_projection::{Binding, RolloutId};
///
/// let projecting: Binding<&str> = Binding::Rollout(RolloutId::new(1, 0));
/// assert!(projecting.is_projection());
/// assert_eq!(projecting.best(), None);
///
/// let executing = Binding::Chosen(vec!["left", "right"]);
/// assert_eq!(executing.best(), Some(&"left"));
/// assert_eq!(executing.ranked(), ["left", "right"]);
/// assert_eq!(executing.rollout(), None);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum Binding<P> {
    /// A rollout of the projection.
    Rollout(RolloutId),
    /// The execution: the successful rollouts' parameters, cheapest first
    /// (empty when none succeeded).
    Chosen(Vec<P>),
}

impl<P> Binding<P> {
    /// Whether the segment runs in projection.
    pub fn is_projection(&self) -> bool {
        matches!(self, Binding::Rollout(_))
    }

    /// The rollout, in projection.
    pub fn rollout(&self) -> Option<RolloutId> {
        match self {
            Binding::Rollout(id) => Some(*id),
            Binding::Chosen(_) => None,
        }
    }

    /// The chosen parameters, in execution, if a rollout succeeded.
    pub fn best(&self) -> Option<&P> {
        self.ranked().first()
    }

    /// The parameters of every successful rollout, best first (the choice
    /// and its fallbacks); empty in projection.
    pub fn ranked(&self) -> &[P] {
        match self {
            Binding::Rollout(_) => &[],
            Binding::Chosen(ranked) => ranked,
        }
    }
}

//! The one error type of the crate: authoring mistakes, never plan failures.

use prospect_designators::{DesignatorError, Kind};

use crate::SimTime;

/// An authoring mistake that stops a run.
///
/// Plan failures (an unreachable pose, a collision) are *not* errors: they
/// are [`Failure`](crate::Failure) values recorded in the task tree. A
/// `PlanError` means the program itself is wrong and must be fixed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// `perform` was called for a designator no plan is registered for.
    /// Register one with [`Plans::register`](crate::Plans::register).
    #[error("no plan registered for {kind} designators of type {}", type_name.as_deref().unwrap_or("<none>"))]
    NoPlan {
        /// The kind of the designator.
        kind: Kind,
        /// Its `type`, if it has one.
        type_name: Option<String>,
    },
    /// A designator could not be resolved because no rule applies to it,
    /// or its text is malformed.
    #[error(transparent)]
    Designator(#[from] DesignatorError),
    /// Every task waits and no simulated timer is pending: the plan awaits
    /// something that never happens (e.g. a future from another runtime).
    /// Plans may only await plan-core's own futures.
    #[error("the run is stalled at simulated time {time}: every task waits and no timer is set")]
    Stalled {
        /// The simulated time at which the run stalled.
        time: SimTime,
    },
    /// A [`Ctx`](crate::Ctx) handle outlived its run (it was stored in the
    /// run's state or observer), so the state cannot be handed back.
    #[error("a Ctx handle outlived its run; do not store Ctx in the run state")]
    CtxLeaked,
    /// A domain's failure class cannot join the hierarchy
    /// ([`FailureClasses::new`](crate::FailureClasses::new)): rename it or
    /// fix its parents as the problem says.
    #[error("failure class \"{name}\": {problem}")]
    FailureClass {
        /// The class's name.
        name: String,
        /// What is wrong with it.
        problem: String,
    },
}

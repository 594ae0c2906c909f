//! How a rollout ended.

use prospect_plan_core::Failure;
use serde::Serialize;

/// How a rollout ended. Only [`Succeeded`](Self::Succeeded) rollouts are
/// ranked and can be chosen.
///
/// ```
/// use prospect_plan_core::{Failure, FailureClass};
/// use prospect_projection::RolloutOutcome;
///
/// let failed = RolloutOutcome::Failed {
///     failure: Failure::new(FailureClass::ManipulationPoseUnreachable, "no IK solution"),
/// };
/// assert!(!failed.is_success());
/// assert_eq!(failed.name(), "failed");
/// assert_eq!(RolloutOutcome::NotRun.name(), "not-run");
/// let json = serde_json::to_value(&failed).unwrap();
/// assert_eq!(json["outcome"], "failed");
/// assert_eq!(json["failure"]["class"], "manipulation-pose-unreachable");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "kebab-case")]
pub enum RolloutOutcome {
    /// The segment succeeded, the reader found its parameters and the cost
    /// function priced them.
    Succeeded,
    /// The segment failed with a plan failure (after its own recovery).
    Failed {
        /// The failure the rollout's root task ended with.
        failure: Failure,
    },
    /// The segment succeeded, but the parameter reader found no parameters
    /// in its task tree (the plan is not structured as the reader expects,
    /// or the reader is too strict).
    NoParameters,
    /// The cost function returned NaN or panicked for this rollout: it
    /// succeeded, but it is not ranked.
    CostFailed {
        /// Why, in a sentence.
        reason: String,
    },
    /// The run ended with an authoring mistake (no plan for a designator, a
    /// rule that erred, a stalled run): fix the plans or the rules.
    AuthoringError {
        /// The [`PlanError`](prospect_plan_core::PlanError)'s message.
        message: String,
    },
    /// The fork, the segment or the parameter reader panicked (a bug); the
    /// other rollouts went on.
    Panicked {
        /// The panic's message.
        message: String,
    },
    /// The projection's deadline passed before the rollout started.
    NotRun,
}

impl RolloutOutcome {
    /// Whether the rollout can be chosen.
    pub fn is_success(&self) -> bool {
        matches!(self, RolloutOutcome::Succeeded)
    }

    /// A stable kebab-case name: `succeeded`, `failed`, `no-parameters`,
    /// `cost-failed`, `authoring-error`, `panicked`, `not-run` (the `outcome`
    /// field of the serialized form).
    pub fn name(&self) -> &'static str {
        match self {
            RolloutOutcome::Succeeded => "succeeded",
            RolloutOutcome::Failed { .. } => "failed",
            RolloutOutcome::NoParameters => "no-parameters",
            RolloutOutcome::CostFailed { .. } => "cost-failed",
            RolloutOutcome::AuthoringError { .. } => "authoring-error",
            RolloutOutcome::Panicked { .. } => "panicked",
            RolloutOutcome::NotRun => "not-run",
        }
    }
}

impl RolloutOutcome {
    /// The outcome as one short string: `None` when it succeeded, the class
    /// of the failure it ended with, or the outcome's name and why.
    ///
    /// ```
    /// use prospect_plan_core::{Failure, FailureClass};
    /// use prospect_projection::RolloutOutcome;
    /// let failed = RolloutOutcome::Failed {
    ///     failure: Failure::new(FailureClass::ObjectUnreachable, "no base location"),
    /// };
    /// assert_eq!(failed.brief().as_deref(), Some("object-unreachable"));
    /// assert_eq!(RolloutOutcome::Succeeded.brief(), None);
    /// assert_eq!(RolloutOutcome::NotRun.brief().as_deref(), Some("not-run"));
    /// ```
    pub fn brief(&self) -> Option<String> {
        match self {
            RolloutOutcome::Succeeded => None,
            RolloutOutcome::Failed { failure } => Some(failure.class.name().to_owned()),
            other => Some(other.to_string()),
        }
    }
}

impl std::fmt::Display for RolloutOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())?;
        match self {
            RolloutOutcome::Failed { failure } => write!(f, ": {failure}"),
            RolloutOutcome::CostFailed { reason } => write!(f, ": {reason}"),
            RolloutOutcome::AuthoringError { message } | RolloutOutcome::Panicked { message } => {
                write!(f, ": {message}")
            }
            RolloutOutcome::Succeeded | RolloutOutcome::NoParameters | RolloutOutcome::NotRun => {
                Ok(())
            }
        }
    }
}

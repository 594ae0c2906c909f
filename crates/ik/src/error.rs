//! The one error enum of the crate, [`IkError`].
//!
//! ik depends on nalgebra only, so `Display` and `Error` are written by hand.

use std::fmt;

/// Everything that can go wrong when building a kinematic tree or chain,
/// evaluating it or solving IK. Each variant's documentation says how to fix
/// its cause.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum IkError {
    /// The solver used up its iteration, restart or time budget before it met
    /// both tolerances. The fields describe the best configuration found
    /// (smallest weighted residual). Fix: check that the target is reachable
    /// (see [`Chain::may_reach`](crate::Chain::may_reach)), loosen the
    /// tolerances or raise the budget in [`IkConfig`](crate::IkConfig).
    NotConverged {
        /// Position error of `best_q` (metres).
        position_error: f64,
        /// Orientation error of `best_q` (radians).
        orientation_error: f64,
        /// Iterations spent, summed over all attempts.
        iterations: usize,
        /// Random restarts spent.
        restarts: usize,
        /// The best configuration found, inside the limits.
        best_q: Vec<f64>,
    },
    /// A slice or buffer has the wrong length. Fix: size it as stated, e.g.
    /// `q` with [`Chain::dof`](crate::Chain::dof) entries or `out` with
    /// [`KinematicTree::link_count`](crate::KinematicTree::link_count).
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// The length that was expected.
        expected: usize,
        /// The length that was given.
        actual: usize,
    },
    /// A number is NaN or infinite. Fix: the named input (a joint origin,
    /// axis, limit, mimic factor, configuration entry or target pose).
    NonFinite {
        /// Which input, e.g. `"origin of joint r_elbow_flex_joint"` or `"q[3]"`.
        what: String,
    },
    /// No link of that name. Fix: spell it as in the robot description.
    UnknownLink(String),
    /// No joint (or no joint variable) of that name. Fix: spell it as in the
    /// robot description; fixed and mimic joints are not variables.
    UnknownJoint(String),
    /// Two links share a name. Fix: link names must be unique.
    DuplicateLink(String),
    /// Two joints share a name. Fix: joint names must be unique.
    DuplicateJoint(String),
    /// A link names a parent link that does not exist.
    UnknownParent {
        /// The link whose parent is missing.
        link: String,
        /// The missing parent's name.
        parent: String,
    },
    /// The links do not form exactly one tree: there is no root (every link
    /// has a parent), more than one root, or a cycle. Fix: exactly one link
    /// has `parent: None` and every other link reaches it through parents.
    NotATree {
        /// What is wrong, in one sentence.
        reason: String,
    },
    /// A joint's lower limit is above its upper limit. Fix: swap them.
    InvalidLimits {
        /// The joint.
        joint: String,
        /// Its lower limit.
        lower: f64,
        /// Its upper limit.
        upper: f64,
    },
    /// A mimic joint names a master that is not a movable joint of the tree,
    /// or mimic joints follow each other in a cycle. Fix: the master must be
    /// a revolute, continuous or prismatic joint of the same tree.
    InvalidMimic {
        /// The mimic joint.
        joint: String,
        /// The master it names.
        master: String,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// The requested chain's root link is not an ancestor of its tip link.
    /// Fix: pick a root on the path from the tree's root to the tip.
    NotAnAncestor {
        /// The requested root link.
        root: String,
        /// The requested tip link.
        tip: String,
    },
    /// An [`IkConfig`](crate::IkConfig) field is out of range. Fix: as stated.
    InvalidConfig(&'static str),
}

impl fmt::Display for IkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkError::NotConverged {
                position_error,
                orientation_error,
                iterations,
                restarts,
                ..
            } => write!(
                f,
                "IK did not converge after {iterations} iterations and {restarts} restarts \
                 (best: position error {position_error:.3e} m, orientation error \
                 {orientation_error:.3e} rad)"
            ),
            IkError::DimensionMismatch {
                what,
                expected,
                actual,
            } => write!(f, "{what} has {actual} entries, expected {expected}"),
            IkError::NonFinite { what } => write!(f, "{what} is not finite (NaN or infinite)"),
            IkError::UnknownLink(name) => write!(f, "unknown link `{name}`"),
            IkError::UnknownJoint(name) => write!(f, "unknown joint `{name}`"),
            IkError::DuplicateLink(name) => write!(f, "duplicate link name `{name}`"),
            IkError::DuplicateJoint(name) => write!(f, "duplicate joint name `{name}`"),
            IkError::UnknownParent { link, parent } => {
                write!(f, "link `{link}` names unknown parent link `{parent}`")
            }
            IkError::NotATree { reason } => write!(f, "the links do not form a tree: {reason}"),
            IkError::InvalidLimits {
                joint,
                lower,
                upper,
            } => write!(
                f,
                "joint `{joint}` has lower limit {lower} above its upper limit {upper}"
            ),
            IkError::InvalidMimic {
                joint,
                master,
                reason,
            } => write!(f, "mimic joint `{joint}` (master `{master}`): {reason}"),
            IkError::NotAnAncestor { root, tip } => write!(
                f,
                "link `{root}` is not an ancestor of link `{tip}`, so there is no chain between them"
            ),
            IkError::InvalidConfig(what) => write!(f, "invalid IK configuration: {what}"),
        }
    }
}

impl std::error::Error for IkError {}

#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod bench;
mod chain;
mod cpu;
mod error;
mod frame;
mod jacobian;
mod joint;
mod linalg;
mod math;
mod residual;
pub mod rng;
mod sincos;
mod solver;
mod subset;
mod tree;

pub use chain::{Chain, Wrist};
pub use error::IkError;
pub use joint::{JointKind, JointLimits, JointSpec, MimicSpec};
pub use math::{Jacobian, Pose, Real, Rotation, Translation, UnitVector3, Vector3};
pub use residual::pose_error;
pub use solver::{IkConfig, IkSolution, IkWorkspace, solve, solve_with};
pub use subset::FkSubset;
pub use tree::{KinematicTree, LinkSpec, Variable};

#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod binding;
mod options;
mod outcome;
mod project;
mod record;
mod rollout;
mod rollout_id;
mod with_projected_task_tree;

pub use binding::Binding;
pub use options::ProjectionOptions;
pub use outcome::RolloutOutcome;
pub use project::project;
pub use record::ProjectionRecord;
pub use rollout::{Rollout, RolloutSummary};
pub use rollout_id::{RolloutId, RolloutStart};
pub use with_projected_task_tree::{WITH_PROJECTED_TASK_TREE, with_projected_task_tree};

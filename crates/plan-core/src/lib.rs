#![doc = include_str!("../README.md")]

mod clock;
mod compose;
mod ctx;
mod error;
mod executor;
mod failure;
mod failure_class;
mod observer;
mod plans;
mod program;
mod recorder;
mod seed;
mod status;
mod task_path;
mod task_tree;
mod time;

pub use clock::{Sleep, YieldNow};
pub use compose::{
    Recovery, RetryCounter, par, pursue, seq, try_all, try_in_order, with_failure_handling,
};
pub use ctx::Ctx;
pub use error::PlanError;
pub use failure::{Failure, FailureDetails};
pub use failure_class::{DomainClass, FailureClass, FailureClasses, UnknownFailureClass};
pub use observer::{Observer, StatusChange, StatusCounts, StatusLog};
pub use plans::{Plan, PlanResult, Plans};
pub use program::{Program, Report, RunConfig};
pub use recorder::TaskTreeBuilder;
pub use seed::derive_seed;
pub use status::Status;
pub use task_path::{TaskPath, split_segment};
pub use task_tree::{Descendants, NodeId, TaskNode, TaskTree};
pub use time::{SimTime, Timestamp};

//! The plan language on Rust async.
//!
//! A *plan* is an async function that performs designators through its
//! [`Ctx`]: [`Ctx::perform`] creates a task in the task tree, grounds the
//! designator with the reasoning rules and runs the plan registered for its
//! kind and type ([`Plans`]). Plans compose with [`seq`], [`par`],
//! [`pursue`], [`try_in_order`], [`try_all`] and [`with_failure_handling`]
//! with [`RetryCounter`]s that move designators to their next solution.
//!
//! A plan fails with a [`Failure`] value: a [`FailureClass`] from the
//! hierarchy of the paper and CRAM (queried with
//! [`is_a`](FailureClass::is_a)) plus details. Failures are data in the
//! task tree; [`PlanError`] is only for authoring mistakes.
//!
//! A [`Program`] (plans + rules, `Send + Sync`) runs one run at a time per
//! thread on its own deterministic executor with a simulated clock
//! ([`Ctx::sleep`]); each run leaves a [`TaskTree`] (a plain value) and tells
//! an optional [`Observer`] about every status change.
//!
//! See [`Ctx`] for a two-level plan with a process-module stand-in and
//! [`with_failure_handling`] for retries over the next solutions of a
//! location designator.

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
pub use failure_class::{FailureClass, UnknownFailureClass};
pub use observer::{Observer, StatusChange, StatusLog};
pub use plans::{Plan, PlanResult, Plans};
pub use program::{Program, Report, RunConfig};
pub use recorder::TaskTreeBuilder;
pub use status::Status;
pub use task_path::{TaskPath, split_segment};
pub use task_tree::{Descendants, NodeId, TaskNode, TaskTree};
pub use time::{SimTime, Timestamp};

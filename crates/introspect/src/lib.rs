//! Introspection of task trees: the paper's predicates as a typed API,
//! failure statistics, estimates over runs (rates and means with 95%
//! intervals), and a textual query language.
//!
//! The typed API ([`task`], [`action_subtask`],
//! [`action_task_previous_sibling`], ...) answers the paper's questions in
//! Rust: *what was the last action tried* ([`last_action`]), *which
//! parameters were used* (the grounded designators [`action_subtask`]
//! yields), *did it succeed* ([`task_outcome`]), *what failed*
//! ([`task_failure`], [`FailureStats`]).
//!
//! The query language reads like the paper's listing, for the CLI and
//! Python:
//!
//! ```text
//! action_subtask(P, fetching, T, A), task_outcome(T, succeeded)
//! ```
//!
//! See [`PREDICATES`] for the predicates it knows and [`query`] for an
//! example. This crate reads task trees; it knows nothing of robots or
//! worlds.

mod error;
mod estimate;
mod predicates;
mod query;
mod stats;

pub use error::{IntrospectError, Position};
pub use estimate::{Bootstrap, Estimate, percentile};
pub use predicates::{
    action_of, action_subtask, action_task_next_sibling, action_task_previous_sibling, last_action,
    task, task_created_at, task_ended_at, task_failure, task_outcome, task_path, task_started_at,
};
pub use query::{Answers, Arg, Binding, Goal, PREDICATES, Query, parse_query, query};
pub use stats::FailureStats;

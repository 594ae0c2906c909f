//! Tests of prospect-projection, one file per behaviour.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod fixtures;

mod batches;
mod cost_failures;
mod deadline;
mod fallback_without_success;
mod outcomes;
mod panics_isolated;
mod projection_in_a_plan;
mod same_record_on_any_threads;

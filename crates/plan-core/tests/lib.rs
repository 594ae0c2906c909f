//! Tests of prospect-plan-core, one file per construct.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod fixtures;

mod composition_model;

mod domain_failure_classes;
mod failure_handling;
mod failure_hierarchy;
mod observer_log;
mod par_evaporation;
mod perform_statuses;
mod projection_in_a_plan;
mod pursue_first_wins;
mod runs_on_threads;
mod tree_json_and_text;
mod try_alternatives;

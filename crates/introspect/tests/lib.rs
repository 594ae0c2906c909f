//! Tests of prospect-introspect, one file per scenario.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod transport;

mod domain_failure_classes;
mod failure_stats;
mod query_language;
mod query_parse_errors;
mod transport_questions;

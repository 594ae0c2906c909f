//! Tests of the drawer domain, run by `cargo test --workspace`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod domain_failure_classes;
mod kitchen_with_a_drawer;
mod opening_the_drawer;

//! Tests of prospect-plan-core, one file per construct.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

//! Tests of prospect-introspect, one file per scenario.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

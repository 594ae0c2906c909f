//! The integration tests of prospect-ik, one module per scenario.

// Helpers of this test crate may panic: a panic here is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod pr2_fixture;

mod chain_kinematics;
mod ik_solve;
mod pr2_reference;
mod tree_construction;

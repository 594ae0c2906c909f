//! The integration tests of prospect-ik, one module per scenario.

mod pr2_fixture;

mod chain_kinematics;
mod ik_solve;
mod pr2_reference;
mod tree_construction;

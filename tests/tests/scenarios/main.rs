//! End-to-end scenarios of prospect: one test binary, one module per
//! scenario family. Scenes of their own live in `tests/scenes/` (see
//! `tests/scenes/gen_rooms.py`); the breakfast scene is the one in `assets/`.

// Tests may unwrap (clippy.toml): a panic here is a failed test. The
// fixtures outside `#[test]` functions are test code too.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod breakfast;
mod common;
mod deadline;
mod determinism;
mod fault_isolation;
mod ground_truth;
mod lift_release;
mod narrow_bases;
mod other_robots;
mod recovery;
mod robustness;
mod suggestions;

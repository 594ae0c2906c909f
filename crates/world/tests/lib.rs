//! Integration tests of prospect-world, one file per scenario.

// Fixture helpers outside #[test] functions unwrap too: a failure is a failed test.
#![allow(clippy::unwrap_used)]

mod assets;
mod bad_input;
mod collision;
mod concave;
mod fast_path;
mod loading;
mod real_pr2;
mod world;

use std::path::PathBuf;

/// A file of tests/data.
pub fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// The repository's assets/ folder.
pub fn assets_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

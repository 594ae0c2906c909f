//! End-to-end scenarios live in this package's tests (`tests/scenarios/`).
//! The library holds only the repository README's Rust example, as a
//! doctest: `cargo test -p prospect-scenarios --doc` runs it.

/// The repository's README.md: its ```rust block runs as a doctest (the
/// other blocks are tagged `sh` or `python`, which rustdoc leaves alone).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

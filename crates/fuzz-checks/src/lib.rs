//! The contracts of prospect's fuzz targets, as ordinary functions.
//!
//! Each check takes one input (any bytes) and panics if the code under test
//! breaks its contract on it; otherwise it returns, whether the input was
//! valid or not:
//!
//! - [`designator`]: the designator and value parsers of
//!   `prospect-designators` never panic, and what parses prints (and
//!   serialises to JSON) to text that parses back equal.
//! - [`query`]: the query language of `prospect-introspect` never panics,
//!   parsed queries evaluate over a small task tree and every answer prints.
//! - [`scene`]: `Scene::load` of `prospect-fetch-deliver` never panics on a
//!   scene file and its own errors name that file.
//! - [`urdf`]: URDF loading of `prospect-world` never panics and its errors
//!   name the file.
//!
//! The cargo-fuzz targets of `fuzz/` are one-line calls of these functions,
//! and this crate's test `tests/corpora.rs` replays every input of
//! `fuzz/corpus/<target>/` through them on stable (`cargo test -p
//! prospect-fuzz-checks`). The scene and URDF checks write their input to a
//! file of a [`Scratch`] directory whose links reach the real assets.

// Panicking on a broken contract is what these functions are for: libFuzzer
// reports a panic as a crash and the corpus test reports it as a failure.
#![allow(clippy::panic)]

mod designators;
mod queries;
mod scenes;
mod scratch;
mod urdfs;

pub use designators::designator;
pub use queries::query;
pub use scenes::{scene, scene_in};
pub use scratch::{Scratch, ScratchFile, repo_root, scratch};
pub use urdfs::{urdf, urdf_in};

//! Python bindings of prospect (module `prospect._native`, re-exported by
//! the package `python/prospect`). A thin layer: conversions, the exception
//! hierarchy and the GIL; the logic stays in the Rust crates.
//!
//! - [`errors`]: `prospect.ProspectError` and its subclasses, one mapping per
//!   crate error;
//! - [`kinematics`]: `Robot` (loading, FK, Jacobian, IK, batched IK) and
//!   `Chain`;
//! - [`world`]: `World` (state, collision queries, forks);
//! - [`scene`]: `Scene` (scene files, the built-in breakfast scene,
//!   designator resolution);
//! - [`designator`]: `Designator` (text syntax, Python values);
//! - [`tree`]: `TaskTree`, `Task`, `Failure` (introspection, queries);
//! - [`plans`]: `run`, `project`, `experiment` with the settings of
//!   `prospect.ProjectionSettings`, Python cost functions, and the
//!   experiment's statistics (`estimate_mean`, `estimate_proportion`);
//! - [`suite`]: `suite`, the experiment on many scene files, and the
//!   helpers that pool a sweep's rows as it does;
//! - [`backend`]: process modules written in Python;
//! - [`json`]: results as plain Python values.

pub mod arrays;
pub mod backend;
pub mod designator;
pub mod errors;
pub mod json;
pub mod kinematics;
pub mod plans;
pub mod scene;
pub mod suite;
pub mod tree;
pub mod world;

use pyo3::prelude::*;

/// mimalloc (version 2) instead of the system allocator: a rollout builds
/// and drops many small task-tree nodes, designators and failures, and
/// glibc's malloc spent about a quarter of a rollout's time on them
/// (measured with perf on the breakfast scene). ARCHITECTURE.md,
/// "Allocation", says why version 2.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The native module `prospect._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<kinematics::PyRobot>()?;
    m.add_class::<kinematics::PyChain>()?;
    m.add_class::<kinematics::IkSolution>()?;
    m.add_class::<world::PyWorld>()?;
    m.add_class::<scene::PyScene>()?;
    m.add_class::<designator::PyDesignator>()?;
    m.add_class::<tree::PyTaskTree>()?;
    m.add_class::<tree::PyTask>()?;
    m.add_class::<tree::PyFailure>()?;
    m.add_function(wrap_pyfunction!(plans::run, m)?)?;
    m.add_function(wrap_pyfunction!(plans::project, m)?)?;
    m.add_function(wrap_pyfunction!(plans::experiment, m)?)?;
    m.add_function(wrap_pyfunction!(plans::scenario_runs, m)?)?;
    m.add_function(wrap_pyfunction!(plans::projection_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(plans::derive_run_seed, m)?)?;
    m.add_function(wrap_pyfunction!(plans::estimate_mean, m)?)?;
    m.add_function(wrap_pyfunction!(plans::estimate_proportion, m)?)?;
    m.add_function(wrap_pyfunction!(suite::suite, m)?)?;
    m.add_function(wrap_pyfunction!(suite::is_scene_file, m)?)?;
    m.add_function(wrap_pyfunction!(suite::percentile, m)?)?;
    m.add_function(wrap_pyfunction!(suite::feasible_objects, m)?)?;
    Ok(())
}

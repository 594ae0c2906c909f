//! Python bindings of prospect (module `prospect._native`, re-exported by
//! the package `python/prospect`). A thin layer: conversions, the exception
//! hierarchy and the GIL; the logic stays in the Rust crates.
//!
//! - [`errors`]: `prospect.ProspectError` and its subclasses, one mapping per
//!   crate error;
//! - [`kinematics`]: `Robot` (loading, FK, Jacobian, IK, batched IK) and
//!   `Chain`;
//! - [`world`]: `World` (state, collision queries, forks).

pub mod arrays;
pub mod errors;
pub mod kinematics;
pub mod world;

use pyo3::prelude::*;

/// The native module `prospect._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<kinematics::PyRobot>()?;
    m.add_class::<kinematics::PyChain>()?;
    m.add_class::<kinematics::IkSolution>()?;
    m.add_class::<world::PyWorld>()?;
    Ok(())
}

//! The Python exception hierarchy of prospect and the one mapping from each
//! crate's error to it.
//!
//! ```text
//! ProspectError
//! ├── ParseError            text syntax, TOML (hook for designators and scenes)
//! ├── LoadError             a file that cannot be read
//! │   ├── UrdfError         malformed or impossible URDF, missing or bad mesh
//! │   └── DescriptionError  robot description TOML that does not fit its URDF
//! ├── SceneError            a scene file that does not fit, unknown objects or surfaces, bad world state
//! ├── PlanningError         authoring mistakes: no rule for a designator, a plan that cannot run
//! ├── PlanFailure           raised by a Python process module: a plan failure of a given class
//! └── KinematicsError       unknown joint or link, wrong length, NaN, bad pose
//!     └── IkError           invalid IK options
//!         └── IkNotConverged  no solution within the budget (best_q attached)
//! ```

use prospect_designators::DesignatorError;
use prospect_fetch_deliver::FetchDeliverError;
use prospect_ik::IkError as RustIkError;
use prospect_introspect::IntrospectError;
use prospect_world::WorldError;
use pyo3::exceptions::{PyException, PyKeyboardInterrupt};
use pyo3::prelude::*;
use pyo3::{PyErr, create_exception};

create_exception!(
    prospect,
    ProspectError,
    PyException,
    "Base class of every error raised by prospect."
);
create_exception!(
    prospect,
    ParseError,
    ProspectError,
    "Text that does not parse (designator syntax, TOML)."
);
create_exception!(
    prospect,
    LoadError,
    ProspectError,
    "A file that cannot be read or used."
);
create_exception!(
    prospect,
    UrdfError,
    LoadError,
    "A malformed or impossible URDF, or a missing or bad mesh."
);
create_exception!(
    prospect,
    DescriptionError,
    LoadError,
    "A robot description that is malformed or does not fit its URDF."
);
create_exception!(
    prospect,
    SceneError,
    ProspectError,
    "A scene or world query that names something that is not there."
);
create_exception!(
    prospect,
    PlanningError,
    ProspectError,
    "A plan that cannot run (authoring mistakes, not plan failures)."
);
create_exception!(
    prospect,
    PlanFailure,
    ProspectError,
    "Raise it in a Python process module to fail the motion with a failure class of the paper: PlanFailure(failure_class, message)."
);
create_exception!(
    prospect,
    KinematicsError,
    ProspectError,
    "Bad kinematic input: unknown joint or link, wrong length, non-finite number, not a rigid transform."
);
create_exception!(
    prospect,
    IkError,
    KinematicsError,
    "An IK solve that cannot run or did not succeed."
);
create_exception!(
    prospect,
    IkNotConverged,
    IkError,
    "IK used up its budget; attributes best_q, position_error, orientation_error, iterations, restarts."
);

/// Every error of the binding layer: one variant per crate error, plus
/// messages raised here. `?` converts into it; pyo3 converts it into the
/// Python hierarchy through `From<Error> for PyErr`.
#[derive(Debug)]
pub enum Error {
    /// An error of `prospect-world`.
    World(WorldError),
    /// An error of `prospect-ik`.
    Ik(RustIkError),
    /// An error of `prospect-designators`.
    Designator(DesignatorError),
    /// An error of `prospect-introspect`.
    Introspect(IntrospectError),
    /// An error of `prospect-fetch-deliver`.
    FetchDeliver(FetchDeliverError),
    /// Bad kinematic input detected here (raised as `KinematicsError`).
    Kinematics(String),
    /// Bad arguments of another kind (raised as `ValueError`).
    Value(String),
    /// An error that already is a Python exception.
    Py(PyErr),
}

impl From<WorldError> for Error {
    fn from(e: WorldError) -> Self {
        Error::World(e)
    }
}

impl From<RustIkError> for Error {
    fn from(e: RustIkError) -> Self {
        Error::Ik(e)
    }
}

impl From<DesignatorError> for Error {
    fn from(e: DesignatorError) -> Self {
        Error::Designator(e)
    }
}

impl From<IntrospectError> for Error {
    fn from(e: IntrospectError) -> Self {
        Error::Introspect(e)
    }
}

impl From<FetchDeliverError> for Error {
    fn from(e: FetchDeliverError) -> Self {
        Error::FetchDeliver(e)
    }
}

impl From<PyErr> for Error {
    fn from(e: PyErr) -> Self {
        Error::Py(e)
    }
}

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        match e {
            Error::World(e) => world_error(e),
            Error::Ik(e) => ik_error(e),
            Error::Designator(e) => designator_error(e),
            Error::Introspect(e) => ParseError::new_err(e.to_string()),
            Error::FetchDeliver(e) => fetch_deliver_error(e),
            Error::Kinematics(m) => KinematicsError::new_err(m),
            Error::Value(m) => pyo3::exceptions::PyValueError::new_err(m),
            Error::Py(e) => e,
        }
    }
}

/// The Python exception for an error of `prospect-world`.
fn world_error(e: WorldError) -> PyErr {
    let message = e.to_string();
    match e {
        WorldError::Io { .. } => LoadError::new_err(message),
        WorldError::MalformedUrdf { .. }
        | WorldError::InvalidUrdf { .. }
        | WorldError::MeshNotFound { .. }
        | WorldError::BadMesh { .. }
        | WorldError::Kinematics { .. } => UrdfError::new_err(message),
        WorldError::MalformedDescription { .. } | WorldError::InvalidDescription { .. } => {
            DescriptionError::new_err(message)
        }
        WorldError::UnknownJoint { .. }
        | WorldError::UnknownLink { .. }
        | WorldError::NonFinite { .. } => KinematicsError::new_err(message),
        _ => SceneError::new_err(message),
    }
}

/// The Python exception for an error of `prospect-designators`.
fn designator_error(e: DesignatorError) -> PyErr {
    match e {
        DesignatorError::Parse { .. } => ParseError::new_err(e.to_string()),
        _ => PlanningError::new_err(e.to_string()),
    }
}

/// The Python exception for an error of `prospect-fetch-deliver`.
fn fetch_deliver_error(e: FetchDeliverError) -> PyErr {
    match e {
        FetchDeliverError::Io { .. } => LoadError::new_err(e.to_string()),
        FetchDeliverError::World(w) => world_error(w),
        FetchDeliverError::Designator(d) => designator_error(d),
        FetchDeliverError::Interrupted => PyKeyboardInterrupt::new_err(e.to_string()),
        _ => SceneError::new_err(e.to_string()),
    }
}

/// The Python exception for an error of `prospect-ik`; `NotConverged`
/// carries its numbers as attributes.
fn ik_error(e: RustIkError) -> PyErr {
    let message = e.to_string();
    match e {
        RustIkError::NotConverged {
            position_error,
            orientation_error,
            iterations,
            restarts,
            best_q,
        } => Python::attach(|py| {
            let err = IkNotConverged::new_err(message);
            let value = err.value(py);
            let set = || -> PyResult<()> {
                value.setattr("best_q", numpy::PyArray1::from_vec(py, best_q))?;
                value.setattr("position_error", position_error)?;
                value.setattr("orientation_error", orientation_error)?;
                value.setattr("iterations", iterations)?;
                value.setattr("restarts", restarts)?;
                Ok(())
            };
            match set() {
                Ok(()) => err,
                Err(other) => other,
            }
        }),
        RustIkError::InvalidConfig(_) => IkError::new_err(message),
        _ => KinematicsError::new_err(message),
    }
}

/// Adds every exception class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ProspectError", py.get_type::<ProspectError>())?;
    m.add("ParseError", py.get_type::<ParseError>())?;
    m.add("LoadError", py.get_type::<LoadError>())?;
    m.add("UrdfError", py.get_type::<UrdfError>())?;
    m.add("DescriptionError", py.get_type::<DescriptionError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("PlanningError", py.get_type::<PlanningError>())?;
    m.add("PlanFailure", py.get_type::<PlanFailure>())?;
    m.add("KinematicsError", py.get_type::<KinematicsError>())?;
    m.add("IkError", py.get_type::<IkError>())?;
    m.add("IkNotConverged", py.get_type::<IkNotConverged>())?;
    Ok(())
}

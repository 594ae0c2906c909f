//! The one error type of `prospect-world`.
//!
//! Every message names the file and the element it is about, so that a user
//! can find and fix the cause without a debugger, e.g.
//! `pr2.urdf: joint "r_elbow_flex_joint": mimic master "foo" is not a joint`.

use std::path::{Path, PathBuf};

/// Everything that can go wrong while loading or querying a world.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WorldError {
    /// A file could not be read (missing, permissions, ...).
    #[error("{}: cannot read: {source}", file.display())]
    Io {
        /// The file that could not be read.
        file: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A URDF file is not valid XML or not a valid URDF.
    #[error("{}: malformed URDF: {message}", file.display())]
    MalformedUrdf {
        /// The URDF file.
        file: PathBuf,
        /// What the URDF parser said.
        message: String,
    },
    /// A URDF is well-formed but describes an impossible robot (a joint names
    /// a link that does not exist, a link has two parents, a cycle, ...).
    #[error("{}: {element}: {message}", file.display())]
    InvalidUrdf {
        /// The URDF file.
        file: PathBuf,
        /// The element, e.g. `joint "r_elbow_flex_joint"`.
        element: String,
        /// What is wrong with it.
        message: String,
    },
    /// A mesh referenced by a URDF could not be found on the search path.
    #[error("{}: {element}: mesh \"{uri}\" not found (looked in: {})", file.display(), looked_in.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    MeshNotFound {
        /// The URDF file.
        file: PathBuf,
        /// The element, e.g. `link "base_link" collision 0`.
        element: String,
        /// The mesh URI as written in the URDF.
        uri: String,
        /// Every path that was tried.
        looked_in: Vec<PathBuf>,
    },
    /// A mesh file exists but cannot be used (unknown format, parse error,
    /// no triangles, degenerate hull).
    #[error("{}: {element}: mesh {}: {message}", file.display(), mesh.display())]
    BadMesh {
        /// The URDF file that references the mesh.
        file: PathBuf,
        /// The element, e.g. `link "base_link" collision 0`.
        element: String,
        /// The mesh file.
        mesh: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// A collision mode is given for a link that the URDF does not have
    /// ([`LoadConfig::link_collision`](crate::LoadConfig::link_collision)):
    /// check the link's spelling against the URDF's `<link name>`s.
    #[error("{}: a collision mode is given for link \"{link}\", which it does not have", file.display())]
    UnknownCollisionLink {
        /// The URDF file.
        file: PathBuf,
        /// The link name as given.
        link: String,
    },
    /// A robot description file is not valid TOML or has unknown/missing keys.
    #[error("{}: malformed robot description: {message}", file.display())]
    MalformedDescription {
        /// The description file.
        file: PathBuf,
        /// What the TOML parser said.
        message: String,
    },
    /// A robot description names something that does not fit its URDF.
    #[error("{}: {table}: {message}", file.display())]
    InvalidDescription {
        /// The description file.
        file: PathBuf,
        /// The table and entry, e.g. `[[arms]] "right"`.
        table: String,
        /// What is wrong, e.g. `tool_frame "x": no such link in pr2.urdf`.
        message: String,
    },
    /// A joint name that the robot does not have (or that is not an
    /// independent variable, e.g. a fixed or mimic joint).
    #[error("{source_name}: unknown joint \"{joint}\" in a configuration")]
    UnknownJoint {
        /// The robot (its URDF file name) the configuration was meant for.
        source_name: String,
        /// The joint name as given.
        joint: String,
    },
    /// A link name that the robot or environment does not have.
    #[error("{source_name}: unknown link \"{link}\"")]
    UnknownLink {
        /// The robot or environment (its URDF file name).
        source_name: String,
        /// The link name as given.
        link: String,
    },
    /// An object name that the world does not have.
    #[error("world: unknown object \"{object}\"")]
    UnknownObject {
        /// The object name as given.
        object: String,
    },
    /// Two objects with the same name.
    #[error("world: object \"{object}\" is defined twice")]
    DuplicateObject {
        /// The object name.
        object: String,
    },
    /// A support surface name that the environment does not have.
    #[error("{source_name}: no support surface \"{surface}\"")]
    UnknownSurface {
        /// The environment (its URDF file name).
        source_name: String,
        /// The surface name as given.
        surface: String,
    },
    /// A NaN or infinite number where a finite one is required.
    #[error("{what}: value {value} is not finite")]
    NonFinite {
        /// What the number was for, e.g. `base pose x` or `object "milk" pose`.
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A geometric parameter out of range (negative radius, empty mesh, ...).
    #[error("{what}: {message}")]
    InvalidGeometry {
        /// What the geometry was for.
        what: String,
        /// What is wrong with it.
        message: String,
    },
    /// The kinematics library refused the robot's kinematic tree.
    #[error("{}: kinematic tree: {message}", file.display())]
    Kinematics {
        /// The URDF file.
        file: PathBuf,
        /// What `prospect-ik` said.
        message: String,
    },
}

impl WorldError {
    pub(crate) fn io(file: &Path, source: std::io::Error) -> Self {
        WorldError::Io {
            file: file.to_path_buf(),
            source,
        }
    }

    pub(crate) fn invalid_urdf(
        file: &Path,
        element: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        WorldError::InvalidUrdf {
            file: file.to_path_buf(),
            element: element.into(),
            message: message.into(),
        }
    }
}

/// Checks that `value` is finite, naming `what` in the error otherwise.
pub(crate) fn finite(what: impl FnOnce() -> String, value: f64) -> Result<f64, WorldError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(WorldError::NonFinite {
            what: what(),
            value,
        })
    }
}

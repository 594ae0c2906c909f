//! The one error type of the domain crate: authoring mistakes (bad scene
//! files, unknown names, impossible settings). Plan failures are not errors:
//! they are values in the task tree.

use std::path::PathBuf;

/// What went wrong while loading a scene or setting up a run.
#[derive(Debug, thiserror::Error)]
pub enum FetchDeliverError {
    /// A scene file could not be read.
    #[error("{}: {message}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A scene file is not valid TOML or does not match the scene format
    /// (docs/scene.md); the message gives line and column.
    #[error("{}: {message}", file.display())]
    SceneSyntax {
        /// The file.
        file: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A scene file is well-formed but says something impossible: an unknown
    /// name, a NaN, an object inside a wall, an empty search surface.
    #[error("{}: {element}: {message}", file.display())]
    SceneInvalid {
        /// The file.
        file: PathBuf,
        /// Which part of the file, e.g. `[[objects]] "milk"`.
        element: String,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// The world (URDF, meshes, robot description) could not be built.
    #[error(transparent)]
    World(#[from] prospect_world::WorldError),
    /// A designator or rule was malformed.
    #[error(transparent)]
    Designator(#[from] prospect_designators::DesignatorError),
    /// A request that cannot be carried out: an unknown object, zero rollouts.
    #[error("{0}")]
    Invalid(String),
    /// The caller asked a long run (an experiment) to stop before it finished.
    #[error("interrupted before the last run finished")]
    Interrupted,
}

impl FetchDeliverError {
    /// A [`FetchDeliverError::SceneInvalid`] for `element` of `file`.
    pub fn invalid(
        file: &std::path::Path,
        element: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        FetchDeliverError::SceneInvalid {
            file: file.to_path_buf(),
            element: element.into(),
            message: message.into(),
        }
    }
}

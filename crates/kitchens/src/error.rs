//! The one error type of the kitchen generator.

use std::path::PathBuf;

/// What stopped [`crate::generate`].
#[derive(Debug, thiserror::Error)]
pub enum KitchenError {
    /// The options ask for something impossible (no scenes, no attempts).
    #[error("{0}")]
    InvalidOptions(String),
    /// The robot description could not be loaded, or it describes a robot
    /// the generator cannot build kitchens for (no mobile base, no gripper).
    /// Check it with `prospect robot check FILE`.
    #[error("robot description {}: {message}", file.display())]
    Robot {
        /// The description file.
        file: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// A file or folder could not be written or read; `path` says which.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// An embedded object model did not load (a broken build).
    #[error("object model {name}: {message}")]
    Model {
        /// The model's name.
        name: String,
        /// What the loader said.
        message: String,
    },
    /// Every candidate of one scene was rejected. Raise
    /// [`crate::GenerateOptions::max_attempts`], or look at `last` (the
    /// last rejection) for a generator or acceptance problem.
    #[error("scene {scene}: all {attempts} candidates were rejected (the last: {last})")]
    Exhausted {
        /// The scene's name.
        scene: String,
        /// How many candidates were tried.
        attempts: usize,
        /// Why the last one was rejected.
        last: String,
    },
    /// The caller's acceptance check (a feasibility oracle) failed on a
    /// scene file, rather than answering yes or no.
    #[error("{}: acceptance check failed: {source}", file.display())]
    Accept {
        /// The scene file it was checking.
        file: PathBuf,
        /// Its error.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

impl KitchenError {
    /// A [`KitchenError::Io`] for `path`.
    pub(crate) fn io(path: &std::path::Path, e: &std::io::Error) -> Self {
        KitchenError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

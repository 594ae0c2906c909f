//! What can go wrong loading the drawer domain.

use std::path::PathBuf;

/// An error loading the kitchen, the drawer or the robot. Plan failures
/// are not errors: they are in the task tree.
#[derive(Debug, thiserror::Error)]
pub enum DrawerError {
    /// A file could not be read or does not describe a valid robot or
    /// environment: the message says which element.
    #[error(transparent)]
    World(#[from] prospect_world::WorldError),
    /// The drawer file lacks a link or joint the domain needs: add it (see
    /// `assets/drawer.urdf` for the names).
    #[error(
        "{file}: no {what} \"{name}\": the drawer needs it (see examples/drawer/assets/drawer.urdf)"
    )]
    Missing {
        /// The drawer file.
        file: PathBuf,
        /// `link` or `prismatic joint`.
        what: &'static str,
        /// The name looked for.
        name: String,
    },
    /// The robot description names no arm: opening a drawer needs one.
    #[error("{file}: the robot has no arm: opening a drawer needs one")]
    NoArm {
        /// The robot description file.
        file: PathBuf,
    },
}

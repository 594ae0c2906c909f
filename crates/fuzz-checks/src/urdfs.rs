//! URDF loading (crates/world).

use std::path::Path;

use prospect_world::loader::load_robot_model;
use prospect_world::{Environment, LoadConfig, Robot, RobotDescription, WorldError};

use crate::scratch::{Scratch, scratch};

/// [`urdf_in`] the process's [`scratch`] directory.
///
/// # Panics
///
/// As [`urdf_in`], and if the scratch directory cannot be laid out.
pub fn urdf(data: &[u8]) {
    urdf_in(scratch(), data);
}

/// Checks URDF loading on `data`: any bytes, written to a `.urdf` file in
/// `scratch` (`<dir>/urdf/`), either load as a robot model (kinematic tree
/// and collision shapes) with `loader::load_robot_model`, then as an
/// environment and as a robot with the minimal description, or are a
/// `WorldError` whose message names the file (by its path or name), never a
/// panic. (URDF has no printer here, so there is no round trip.)
///
/// # Panics
///
/// If loading panics or an error names no file, or the file cannot be
/// written.
pub fn urdf_in(scratch: &Scratch, data: &[u8]) {
    let file = match scratch.write("urdf", "urdf", data) {
        Ok(f) => f,
        Err(e) => panic!("fuzz scratch write: {e}"),
    };
    let path = file.path();
    if let Err(e) = load(path) {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default();
        let message = e.to_string();
        assert!(
            message.contains(&*name),
            "error names no file ({name}): {message}"
        );
    }
}

fn load(path: &Path) -> Result<(), WorldError> {
    let model = load_robot_model(path, &LoadConfig::default())?;
    Environment::new(&model, &[])?;
    let description = RobotDescription::minimal(&model);
    Robot::new(model, description, path)?;
    Ok(())
}

//! URDF loading (crates/world `loader`): any text, written to a `.urdf`
//! file, either loads as a robot model (kinematic tree and collision
//! shapes), then as a robot with the minimal description and as an
//! environment, or is a `WorldError` that names the file (by its path or
//! name), never a panic.
//! (URDF has no printer here, so there is no round trip.)
#![no_main]

use libfuzzer_sys::fuzz_target;
use prospect_world::loader::load_robot_model;
use prospect_world::{Environment, LoadConfig, Robot, RobotDescription, WorldError};

fuzz_target!(|data: &[u8]| {
    let path = prospect_fuzz::write_scratch("urdf/fuzz.urdf", data);
    if let Err(e) = load(&path) {
        let message = e.to_string();
        assert!(
            message.contains("fuzz.urdf"),
            "error names no file: {message}"
        );
    }
});

fn load(path: &std::path::Path) -> Result<(), WorldError> {
    let model = load_robot_model(path, &LoadConfig::default())?;
    Environment::new(&model, &[])?;
    let description = RobotDescription::minimal(&model);
    Robot::new(model, description, path)?;
    Ok(())
}

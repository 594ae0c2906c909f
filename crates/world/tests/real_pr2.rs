//! Dev-only checks against example-robot-data's real PR2 with its STL
//! meshes: set PROSPECT_EXAMPLE_ROBOT_DATA to the folder that contains
//! `example-robot-data/` (e.g. `.../cmeel.prefix/share`) and run with
//! `--ignored`.

use std::path::PathBuf;
use std::time::Instant;

use prospect_world::{LoadConfig, loader};

fn share() -> Option<PathBuf> {
    std::env::var_os("PROSPECT_EXAMPLE_ROBOT_DATA").map(PathBuf::from)
}

#[test]
#[ignore = "needs PROSPECT_EXAMPLE_ROBOT_DATA"]
fn real_pr2_loads_with_meshes() {
    let Some(share) = share() else {
        eprintln!("PROSPECT_EXAMPLE_ROBOT_DATA is not set: nothing checked");
        return;
    };
    let urdf = share.join("example-robot-data/robots/pr2_description/urdf/pr2.urdf");
    let config = LoadConfig {
        package_paths: vec![share],
        check_visual_meshes: true,
        ..LoadConfig::default()
    };
    let t = Instant::now();
    let robot = loader::load_robot_urdf(&urdf, &config).unwrap();
    eprintln!(
        "real PR2: {} links, {} with shapes, {} ms",
        robot.model().links().len(),
        robot.bodies().len(),
        t.elapsed().as_millis()
    );
    assert!(robot.bodies().len() >= 30);
    assert!(robot.variable("r_elbow_flex_joint").is_ok());
    assert!(robot.variable("r_gripper_r_finger_joint").is_err(), "mimic");
}

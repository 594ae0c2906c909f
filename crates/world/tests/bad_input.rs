//! Bad input gives a typed error naming the file and the element; no panic.

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use prospect_world::{Environment, LoadConfig, StaticWorld, World, WorldError, loader};

use crate::data;

fn cfg() -> LoadConfig {
    LoadConfig {
        package_paths: vec![data("")],
        ..LoadConfig::default()
    }
}

#[test]
fn malformed_urdf() {
    let e = loader::load_robot_model(&data("malformed.urdf"), &cfg()).unwrap_err();
    assert!(matches!(e, WorldError::MalformedUrdf { .. }), "{e:?}");
    assert!(e.to_string().contains("malformed.urdf"), "{e}");
}

#[test]
fn missing_file() {
    let e = loader::load_robot_model(&data("nope.urdf"), &cfg()).unwrap_err();
    assert!(matches!(e, WorldError::Io { .. }), "{e:?}");
}

#[test]
fn missing_mesh() {
    let e = loader::load_robot_model(&data("missing_mesh.urdf"), &cfg()).unwrap_err();
    assert!(matches!(e, WorldError::MeshNotFound { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("missing_mesh.urdf")
            && msg.contains("link \"obj_link\"")
            && msg.contains("no_such_mesh.obj"),
        "{msg}"
    );
}

#[test]
fn bad_mimic_master() {
    let e = loader::load_robot_model(&data("bad_mimic.urdf"), &cfg()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "bad_mimic.urdf: joint \"finger_b_joint\": mimic master \"foo\" is not a joint".replace(
            "bad_mimic.urdf",
            &data("bad_mimic.urdf").display().to_string()
        )
    );
}

#[test]
fn description_with_unknown_link() {
    let e = loader::load_robot(&data("arm_bad_link.toml")).unwrap_err();
    assert!(matches!(e, WorldError::InvalidDescription { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("arm_bad_link.toml")
            && msg.contains("[[arms]] \"main\"")
            && msg.contains("tool_frame \"tool_tip\": no such link in arm.urdf"),
        "{msg}"
    );
}

#[test]
fn description_with_unknown_joint() {
    let e = loader::load_robot(&data("arm_bad_joint.toml")).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("arm_bad_joint.toml")
            && msg.contains("joint \"elbow\": no such joint in arm.urdf"),
        "{msg}"
    );
}

fn world() -> World {
    let robot = loader::load_robot(&data("arm.toml")).unwrap();
    let milk = prospect_world::ObjectModel::new(
        "milk",
        "milk",
        prospect_world::Geometry::Box {
            size: [0.06, 0.09, 0.2],
        },
    )
    .unwrap();
    World::new(Arc::new(
        StaticWorld::new(robot, Environment::empty(), vec![milk]).unwrap(),
    ))
}

#[test]
fn non_finite_poses() {
    let mut w = world();
    let e = w.set_base(f64::NAN, 0.0, 0.0).unwrap_err();
    assert!(
        matches!(e, WorldError::NonFinite { .. }) && e.to_string().contains("base pose x"),
        "{e}"
    );
    assert!(w.set_base(0.0, f64::INFINITY, 0.0).is_err());
    let bad = Isometry3::from_parts(
        Translation3::new(0.0, f64::NAN, 0.0),
        UnitQuaternion::identity(),
    );
    let e = w.set_object_pose("milk", bad).unwrap_err();
    assert!(e.to_string().contains("object \"milk\" pose"), "{e}");
    let e = w.set_joint("shoulder", f64::NEG_INFINITY).unwrap_err();
    assert!(e.to_string().contains("joint \"shoulder\""), "{e}");
    // Nothing changed.
    assert_eq!(w.state().base.x, 0.0);
}

#[test]
fn unknown_names_in_a_configuration() {
    let mut w = world();
    let e = w.set_joint("elbow", 0.1).unwrap_err();
    assert!(matches!(e, WorldError::UnknownJoint { .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        "arm.urdf: unknown joint \"elbow\" in a configuration"
    );
    // a mimic joint is not settable either
    assert!(w.set_joint("finger_b_joint", 0.0).is_err());
    // set_joints is all or nothing
    assert!(w.set_joints(&[("shoulder", 1.0), ("elbow", 0.0)]).is_err());
    assert_eq!(w.joint("shoulder").unwrap(), 0.3);
    assert!(matches!(
        w.set_object_pose("tea", Isometry3::identity()),
        Err(WorldError::UnknownObject { .. })
    ));
    assert!(matches!(
        w.attach("milk", "hand"),
        Err(WorldError::UnknownLink { .. })
    ));
}

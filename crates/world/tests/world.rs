//! Forks, visibility, placement stability.

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use prospect_world::placement::{StabilityConfig, placement_stability};
use prospect_world::visibility::{VisibilityConfig, object_visibility};
use prospect_world::{Geometry, LoadConfig, ObjectModel, StaticWorld, World, loader};

use crate::data;

fn world() -> World {
    let robot = loader::load_robot(&data("arm.toml")).unwrap();
    let room = loader::load_environment(&data("room.urdf"), &LoadConfig::default()).unwrap();
    let cup = ObjectModel::new(
        "cup",
        "cup",
        Geometry::Cylinder {
            radius: 0.04,
            length: 0.1,
        },
    )
    .unwrap();
    let book = ObjectModel::new(
        "book",
        "book",
        Geometry::Box {
            size: [0.2, 0.3, 0.04],
        },
    )
    .unwrap();
    World::new(Arc::new(
        StaticWorld::new(robot, room, vec![cup, book]).unwrap(),
    ))
}

#[test]
fn forks_are_independent() {
    let mut w = world();
    w.set_base(0.1, 0.2, 0.3).unwrap();
    let mut f = w.fork();
    f.set_base(1.0, 1.0, 1.0).unwrap();
    f.set_joint("shoulder", -1.0).unwrap();
    assert_eq!(w.state().base.x, 0.1);
    assert_eq!(w.joint("shoulder").unwrap(), 0.3);
    assert!(Arc::ptr_eq(w.statics(), f.statics()));
}

#[test]
fn visibility_field_of_view_and_occlusion() {
    let mut w = world();
    let mut s = w.statics().scratch();
    // The camera frame of arm.toml is "base", whose z (the optical axis)
    // points up: an object 2 m above the base, 0.8 m to +x, is in view
    // (22° off the axis, horizontal half angle 30°).
    w.set_object_pose("cup", Isometry3::translation(0.8, 0.0, 2.0))
        .unwrap();
    w.set_object_pose("book", Isometry3::translation(5.0, 5.0, 0.02))
        .unwrap();
    w.set_joint("shoulder", -1.5).unwrap(); // arm out of the way, towards -x
    let v = object_visibility(&w, &mut s, "cup", &VisibilityConfig::default()).unwrap();
    assert!(v.visible && v.visible_fraction > 0.9, "{v:?}");
    // out of view (behind: below the base)
    w.set_object_pose("cup", Isometry3::translation(0.0, 0.0, -1.0))
        .unwrap();
    let v = object_visibility(&w, &mut s, "cup", &VisibilityConfig::default()).unwrap();
    assert!(!v.visible && v.in_view_fraction == 0.0, "{v:?}");
    // occluded by the book held in between
    w.set_object_pose("cup", Isometry3::translation(0.8, 0.0, 2.0))
        .unwrap();
    w.set_object_pose("book", Isometry3::translation(0.6, 0.0, 1.5))
        .unwrap();
    let v = object_visibility(&w, &mut s, "cup", &VisibilityConfig::default()).unwrap();
    assert!(!v.visible, "{v:?}");
    assert!(
        v.occluders.contains(&prospect_world::Body::Object(1)),
        "{v:?}"
    );
    // the arm in the way occludes too
    w.set_object_pose("book", Isometry3::translation(5.0, 5.0, 0.02))
        .unwrap();
    w.set_joint("shoulder", 0.38).unwrap();
    let v = object_visibility(&w, &mut s, "cup", &VisibilityConfig::default()).unwrap();
    assert!(
        v.occluders
            .iter()
            .any(|b| matches!(b, prospect_world::Body::RobotLink(_))),
        "{v:?}"
    );
}

#[test]
fn placement_stability_on_the_table() {
    let mut w = world();
    w.set_object_pose("book", Isometry3::translation(5.0, 5.0, 0.02))
        .unwrap();
    // upright cup on the table top (0.75): stays
    w.set_object_pose("cup", Isometry3::translation(1.0, 0.2, 0.801))
        .unwrap();
    let r = placement_stability(&w, "cup", &StabilityConfig::default()).unwrap();
    assert!(r.stable, "{r:?}");
    // over the table's edge (x edge at 1.3): falls
    w.set_object_pose("cup", Isometry3::translation(1.32, 0.2, 0.801))
        .unwrap();
    let r = placement_stability(&w, "cup", &StabilityConfig::default()).unwrap();
    assert!(!r.stable, "{r:?}");
    // tilted cup standing on its rim edge: tips over
    let tilted = Isometry3::from_parts(
        Translation3::new(1.0, 0.2, 0.82),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.5),
    );
    w.set_object_pose("cup", tilted).unwrap();
    let r = placement_stability(&w, "cup", &StabilityConfig::default()).unwrap();
    assert!(!r.stable, "{r:?}");
}

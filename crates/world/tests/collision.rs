//! Collision answers on the test robot in the test room, by hand.

use std::sync::Arc;

use nalgebra::Isometry3;
use prospect_world::{
    Body, CollisionQuery, Geometry, LoadConfig, ObjectModel, StaticWorld, World, loader,
};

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
    let mut w = World::new(Arc::new(StaticWorld::new(robot, room, vec![cup]).unwrap()));
    w.set_object_pose("cup", Isometry3::translation(1.0, 0.3, 0.8))
        .unwrap();
    w
}

#[test]
fn free_touching_and_inside() {
    let mut w = world();
    let mut s = w.statics().scratch();
    let q = CollisionQuery::default();
    assert!(!w.check(&mut s, &q).unwrap(), "{:?}", w.named_pairs(&s));
    // base box half width 0.2; the wall's face is at x = -0.95
    w.set_base(-0.75, 0.0, 0.0).unwrap();
    assert!(w.check(&mut s, &q).unwrap(), "touching counts");
    w.set_base(-0.7499, 0.0, 0.0).unwrap();
    // the arm's tetra meshes stick out in -x? no: they point +x, so only the base decides
    assert!(!w.check(&mut s, &q).unwrap(), "{:?}", w.named_pairs(&s));
    w.set_base(-1.0, 0.0, 0.0).unwrap();
    assert!(w.check(&mut s, &q).unwrap());
    let names = w.named_pairs(&s);
    assert!(
        names
            .iter()
            .any(|p| p.a.1 == "base" && p.b == ("environment", "wall".to_string())),
        "{names:?}"
    );
}

#[test]
fn arm_hits_table_and_cup() {
    let mut w = world();
    let mut s = w.statics().scratch();
    // base under the table edge, arm swung forward over the table top
    w.set_base(0.3, 0.0, 0.0).unwrap();
    w.set_joint("shoulder", 1.5).unwrap();
    assert!(w.check(&mut s, &CollisionQuery::default()).unwrap());
    assert!(
        s.pairs()
            .iter()
            .any(|p| matches!(p.b, Body::Environment(_))),
        "{:?}",
        w.named_pairs(&s)
    );
    let first = w
        .check(&mut s, &CollisionQuery::default().first_only())
        .unwrap();
    assert!(first && s.pairs().len() == 1);
}

#[test]
fn resting_objects_do_not_collide_but_sinking_ones_do() {
    let mut w = world();
    let mut s = w.statics().scratch();
    let q = CollisionQuery::default();
    // cup bottom exactly on the table top (0.75)
    w.set_object_pose("cup", Isometry3::translation(1.0, 0.3, 0.8))
        .unwrap();
    assert!(!w.check(&mut s, &q).unwrap(), "{:?}", w.named_pairs(&s));
    w.set_object_pose("cup", Isometry3::translation(1.0, 0.3, 0.78))
        .unwrap();
    assert!(w.check(&mut s, &q).unwrap());
    assert_eq!(w.named_pairs(&s)[0].a, ("object", "cup".to_string()));
}

#[test]
fn attached_object_may_touch_its_gripper_only() {
    let mut w = world();
    let mut s = w.statics().scratch();
    w.set_joint("shoulder", 0.0).unwrap();
    let tool = w.link_pose("tool").unwrap();
    w.set_object_pose("cup", tool).unwrap();
    w.attach("cup", "tool").unwrap();
    assert!(
        !w.check(&mut s, &CollisionQuery::robot()).unwrap(),
        "{:?}",
        w.named_pairs(&s)
    );
    // swing the arm: the cup follows
    let before = w.object_pose("cup").unwrap();
    w.set_joint("shoulder", 0.5).unwrap();
    let after = w.object_pose("cup").unwrap();
    assert!((after.translation.vector - before.translation.vector).norm() > 0.1);
    w.detach("cup").unwrap();
    assert_eq!(w.object_pose("cup").unwrap(), after);
}

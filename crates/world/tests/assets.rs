//! The PR2 and kitchens of assets/: they load, the park pose is collision
//! free in the breakfast scene, hand-picked base poses give the right answer.

use std::sync::Arc;

use prospect_world::{CollisionQuery, LoadConfig, StaticWorld, World, loader};

use crate::assets_dir;

fn pr2_in(env: &str) -> World {
    let robot = loader::load_robot(&assets_dir().join("robots/pr2/pr2.toml")).unwrap();
    let env = loader::load_environment(&assets_dir().join(env), &LoadConfig::default()).unwrap();
    World::new(Arc::new(StaticWorld::new(robot, env, vec![]).unwrap()))
}

#[test]
fn pr2_park_pose_is_free() {
    let w = pr2_in("kitchen/kitchen.urdf");
    let r = w.statics().robot();
    assert_eq!(r.arms().len(), 2);
    assert!(r.camera().is_some());
    let mut w = w;
    w.set_base(0.3, 0.5, 0.0).unwrap();
    let mut s = w.statics().scratch();
    assert!(
        !w.check(&mut s, &CollisionQuery::robot()).unwrap(),
        "{:?}",
        w.named_pairs(&s)
    );
}

#[test]
fn pr2_in_boxes12() {
    let mut w = pr2_in("kitchen/boxes12.urdf");
    let mut s = w.statics().scratch();
    assert!(
        !w.check(&mut s, &CollisionQuery::robot_environment())
            .unwrap(),
        "{:?}",
        w.named_pairs(&s)
    );
    w.set_base(1.9, 0.0, 0.0).unwrap();
    assert!(
        w.check(&mut s, &CollisionQuery::robot_environment())
            .unwrap()
    );
}

#[test]
fn kitchen_surfaces() {
    let env = loader::load_environment(
        &assets_dir().join("kitchen/kitchen.urdf"),
        &LoadConfig::default(),
    )
    .unwrap();
    for (name, z) in [
        ("sink_area_surface", 0.85),
        ("kitchen_island_surface", 0.85),
        ("dining_table_surface", 0.74),
    ] {
        let s = env.surface_region(name).unwrap();
        assert!((s.z - z).abs() < 1e-3, "{name}: {s:?}");
    }
}

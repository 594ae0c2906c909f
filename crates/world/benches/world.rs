//! Collision and fork benchmarks on the PR2 of assets/ (divan):
//! `cargo bench -p prospect-world --bench world`.
//!
//! - `check_boxes12`: one full check of the robot (FK of all links included)
//!   against the 12-box kitchen, robot vs environment, on seeded random
//!   configurations of both arms and the torso;
//! - `check_breakfast`: the robot vs the kitchen of primitives, the five
//!   breakfast objects and itself;
//! - `fork_breakfast`: a fork of the breakfast world.
//!
//! A bench that cannot load its assets has nothing to measure: it unwraps.

#![allow(clippy::unwrap_used)]

use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use prospect_world::{CollisionQuery, StaticWorld, World, bench, loader};

fn main() {
    divan::main();
}

fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

fn arm_variables(world: &World) -> Vec<usize> {
    let robot = world.statics().robot();
    let mut v: Vec<usize> = robot
        .arms()
        .iter()
        .flat_map(|a| a.chain.tree_variables().to_vec())
        .collect();
    if let Some(t) = &robot.description().torso {
        v.extend(robot.variable(&t.joint));
    }
    v
}

fn boxes12() -> World {
    let robot = loader::load_robot(&assets().join("robots/pr2/pr2.toml")).unwrap();
    let env = loader::load_environment(&assets().join("kitchen/boxes12.urdf"), &Default::default())
        .unwrap();
    World::new(Arc::new(StaticWorld::new(robot, env, vec![]).unwrap()))
}

/// The breakfast scene (assets/scenes/breakfast.toml): PR2 at (0.3, 0.5, 0).
pub fn breakfast() -> World {
    let robot = loader::load_robot(&assets().join("robots/pr2/pr2.toml")).unwrap();
    let env = loader::load_environment(&assets().join("kitchen/kitchen.urdf"), &Default::default())
        .unwrap();
    let objects: [(&str, [f64; 3], f64); 5] = [
        ("milk", [1.32, 0.10, 0.95], 0.0),
        ("cup", [1.45, 0.30, 0.895], 0.0),
        ("breakfast_cereal", [1.40, 0.55, 1.00], 0.0),
        ("bowl", [1.50, 0.85, 0.8775], 0.0),
        ("spoon", [1.33, 1.10, 0.86], 0.3),
    ];
    let models = objects
        .iter()
        .map(|(n, _, _)| {
            loader::load_object(&assets().join(format!("objects/{n}.urdf")), n, n).unwrap()
        })
        .collect();
    let mut w = World::new(Arc::new(StaticWorld::new(robot, env, models).unwrap()));
    w.set_base(0.3, 0.5, 0.0).unwrap();
    for (n, p, yaw) in objects {
        let pose = Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
        );
        w.set_object_pose(n, pose).unwrap();
    }
    w
}

fn run_checks(bencher: divan::Bencher, world: World, query: CollisionQuery) {
    let configs =
        bench::random_configurations(world.statics().robot(), 1000, 7, &arm_variables(&world));
    let worlds: Vec<World> = configs
        .into_iter()
        .map(|q| {
            let mut w = world.fork();
            let mut s = w.state().clone();
            s.q = q;
            w.set_state(s).unwrap();
            w
        })
        .collect();
    let scratch = RefCell::new(world.statics().scratch());
    let mut i = 0usize;
    bencher.bench_local(|| {
        i = (i + 1) % worlds.len();
        worlds[i].check(&mut scratch.borrow_mut(), &query).unwrap()
    });
}

#[divan::bench]
fn check_boxes12(bencher: divan::Bencher) {
    run_checks(bencher, boxes12(), CollisionQuery::robot_environment());
}

#[divan::bench]
fn check_breakfast(bencher: divan::Bencher) {
    run_checks(bencher, breakfast(), CollisionQuery::robot());
}

#[divan::bench]
fn fork_breakfast(bencher: divan::Bencher) {
    let w = breakfast();
    bencher.bench_local(|| divan::black_box(&w).fork());
}

//! The filtered collision check (bounding cubes, lazy boxes and shape poses,
//! BVH candidates) against a brute-force reference on seeded random
//! configurations of the PR2 of assets/: every robot shape against every
//! environment shape, object and self-collision partner, filtered only by
//! the two shapes' own world boxes. The answer and the set of pairs must be
//! the same.

use std::collections::HashSet;
use std::sync::Arc;

use nalgebra::Isometry3;
use parry3d::bounding_volume::BoundingVolume;
use prospect_world::collision::shapes_collide;
use prospect_world::convert::pose_from_iso;
use prospect_world::{
    Body, CollisionPair, CollisionQuery, CollisionScratch, StaticWorld, World, bench, loader,
};

use crate::assets_dir;

fn pr2_in(env: &str, base: [f64; 2], objects: &[(&str, [f64; 3])]) -> World {
    let a = assets_dir();
    let robot = loader::load_robot(&a.join("robots/pr2/pr2.toml")).unwrap();
    let env = loader::load_environment(&a.join(env), &Default::default()).unwrap();
    let models = objects
        .iter()
        .map(|(n, _)| loader::load_object(&a.join(format!("objects/{n}.urdf")), n, n).unwrap())
        .collect();
    let mut w = World::new(Arc::new(StaticWorld::new(robot, env, models).unwrap()));
    w.set_base(base[0], base[1], 0.0).unwrap();
    for (n, p) in objects {
        w.set_object_pose(n, Isometry3::translation(p[0], p[1], p[2]))
            .unwrap();
    }
    w
}

/// The pairs a brute-force check finds (robot vs environment, objects and
/// itself; no attached objects).
fn brute_force(w: &World, scratch: &CollisionScratch, margin: f32) -> HashSet<CollisionPair> {
    let s = w.statics();
    let robot = s.robot();
    let lp = scratch.link_poses();
    let posed = |b: usize| -> Vec<_> {
        let body = &robot.bodies()[b];
        body.shapes
            .iter()
            .map(|sh| {
                let p = pose_from_iso(&(lp[body.link] * sh.pose));
                (p, sh.shape.compute_aabb(&p).loosened(margin), sh)
            })
            .collect()
    };
    let bodies: Vec<_> = (0..robot.bodies().len()).map(posed).collect();
    let objects: Vec<_> = s
        .objects()
        .iter()
        .zip(scratch.object_poses())
        .map(|(o, iso)| {
            let p = pose_from_iso(&(iso * o.shape_offset));
            (p, o.shape.compute_aabb(&p), o)
        })
        .collect();
    let mut out = HashSet::new();
    for (b, shapes) in bodies.iter().enumerate() {
        let link = robot.bodies()[b].link;
        for (p, aabb, sh) in shapes {
            for e in s.environment().shapes() {
                if aabb.intersects(&e.aabb)
                    && shapes_collide(p, sh.shape.as_ref(), &e.pose, e.shape.as_ref(), margin)
                {
                    out.insert(CollisionPair {
                        a: Body::RobotLink(link),
                        b: Body::Environment(e.link as usize),
                    });
                }
            }
            for (i, (op, oaabb, o)) in objects.iter().enumerate() {
                if aabb.intersects(oaabb)
                    && shapes_collide(p, sh.shape.as_ref(), op, o.shape.as_ref(), margin)
                {
                    out.insert(CollisionPair {
                        a: Body::RobotLink(link),
                        b: Body::Object(i),
                    });
                }
            }
        }
    }
    for &[a, b] in robot.self_collision_pairs() {
        let (a, b) = (a as usize, b as usize);
        let hit = bodies[a].iter().any(|(p1, b1, s1)| {
            bodies[b].iter().any(|(p2, b2, s2)| {
                b1.intersects(b2)
                    && shapes_collide(p1, s1.shape.as_ref(), p2, s2.shape.as_ref(), margin)
            })
        });
        if hit {
            out.insert(CollisionPair {
                a: Body::RobotLink(robot.bodies()[a].link),
                b: Body::RobotLink(robot.bodies()[b].link),
            });
        }
    }
    out
}

fn agree(world: World, n: usize, seed: u64) {
    let robot = world.statics().robot();
    let mut vary: Vec<usize> = robot
        .arms()
        .iter()
        .flat_map(|a| a.chain.tree_variables().to_vec())
        .collect();
    if let Some(t) = &robot.description().torso {
        vary.extend(robot.variable(&t.joint));
    }
    let configs = bench::random_configurations(robot, n, seed, &vary);
    let mut w = world.fork();
    let mut scratch = world.statics().scratch();
    let (mut colliding, mut env_pairs) = (0usize, 0usize);
    for (k, q) in configs.into_iter().enumerate() {
        let mut st = w.state().clone();
        st.q = q;
        w.set_state(st).unwrap();
        let margin = if k % 4 == 3 { 0.02 } else { 0.0 };
        let query = CollisionQuery {
            margin,
            ..CollisionQuery::robot()
        };
        let hit = w.check(&mut scratch, &query).unwrap();
        let found: HashSet<CollisionPair> = scratch.pairs().iter().copied().collect();
        assert_eq!(found.len(), scratch.pairs().len(), "config {k}: duplicates");
        let reference = brute_force(&w, &scratch, margin);
        assert_eq!(found, reference, "config {k}");
        assert_eq!(hit, !reference.is_empty(), "config {k}");
        assert_eq!(
            w.check(&mut scratch, &query.first_only()).unwrap(),
            hit,
            "config {k}: first_only"
        );
        // Robot vs environment alone: the environment pairs.
        w.check(
            &mut scratch,
            &CollisionQuery {
                margin,
                ..CollisionQuery::robot_environment()
            },
        )
        .unwrap();
        let env_only: Vec<CollisionPair> = scratch.pairs().to_vec();
        let env_ref: HashSet<CollisionPair> = reference
            .iter()
            .filter(|p| matches!(p.b, Body::Environment(_)))
            .copied()
            .collect();
        assert_eq!(
            env_only.iter().copied().collect::<HashSet<_>>(),
            env_ref,
            "config {k}"
        );
        colliding += usize::from(hit);
        env_pairs += env_only.len();
    }
    // The configurations exercise both answers and the environment.
    assert!(
        colliding > n / 10 && colliding < n,
        "{colliding} of {n} collide"
    );
    assert!(env_pairs > 0, "no environment pairs");
}

#[test]
fn filtered_check_matches_brute_force_in_boxes12() {
    agree(pr2_in("kitchen/boxes12.urdf", [0.75, 0.0], &[]), 2000, 11);
}

#[test]
fn filtered_check_matches_brute_force_in_breakfast_kitchen() {
    agree(
        pr2_in(
            "kitchen/kitchen.urdf",
            [0.3, 0.5],
            &[
                ("milk", [1.32, 0.10, 0.95]),
                ("cup", [1.45, 0.30, 0.895]),
                ("breakfast_cereal", [1.40, 0.55, 1.00]),
                ("bowl", [1.50, 0.85, 0.8775]),
                ("spoon", [1.33, 1.10, 0.86]),
            ],
        ),
        2000,
        12,
    );
}

//! Projection cannot see the ground truth (issue 4): the simulated reality
//! keeps the true world to itself and lets only noisy percepts into the
//! belief, and projection works from the belief, i.e. from the perceived
//! poses.

use nalgebra::Point3;
use prospect_designators::Pose;
use prospect_fetch_deliver::noise::NoiseModel;
use prospect_fetch_deliver::pose::to_desig;
use prospect_fetch_deliver::process_module::ProcessModules;
use prospect_fetch_deliver::reality::{SimulatedReality, UNKNOWN_POSE_Z};
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};
use prospect_introspect::action_subtask;
use prospect_plan_core::TaskPath;
use prospect_world::BasePose;

use crate::common::{self, object_pose, xy_distance};

/// The breakfast scene with a coarse perception: 8 cm at 2 m, never better
/// than 2 cm, no axis flips (so that poses differ by position, not by a half
/// turn the grasp would not care about).
fn coarse_perception(mut scene: Scene) -> Scene {
    let p = &mut scene.noise.perception;
    p.position_sigma_m = 0.08;
    p.min_position_sigma_m = 0.02;
    p.axis_flip_probability = 0.0;
    scene
}

/// Detections reach the belief; the truth does not.
#[test]
fn the_belief_holds_percepts_never_the_truth() {
    let scene = coarse_perception(common::breakfast());
    let domain = Domain::new(scene.clone()).unwrap();
    let truth = scene.initial.object_pose("milk").unwrap();
    let mut offsets = Vec::new();
    for seed in 0..10 {
        let mut reality = SimulatedReality::new(
            scene.initial.fork(),
            domain.kinematics.clone(),
            scene.noise.clone(),
            scene.timing.clone(),
            seed,
        );
        // Before looking, the belief knows no object: they are all below the floor.
        for o in reality.belief().statics().objects() {
            let z = reality.belief().object_pose(&o.name).unwrap().translation.z;
            assert!(
                (z - UNKNOWN_POSE_Z).abs() < 1e-9,
                "{} known before looking",
                o.name
            );
        }
        // The robot as the scene puts it, 1.1 m in front of the milk.
        let t = truth.translation;
        reality.look_at(Point3::new(t.x, t.y, t.z)).unwrap();
        let (found, _) = reality.detect("milk").unwrap();
        assert_eq!(found.len(), 1);
        let seen = found[0].pose;
        let believed = reality.belief().object_pose("milk").unwrap();
        // The belief is the percept, exactly ...
        assert!(
            (believed.translation.vector - seen.translation.vector).norm() < 1e-12,
            "seed {seed}: belief is not the percept"
        );
        // ... and not the truth, which the reality still knows.
        let off = (believed.translation.vector - truth.translation.vector).norm();
        assert!(off > 1e-6, "seed {seed}: the belief is the ground truth");
        assert!(off < 0.5, "seed {seed}: percept {off} m off");
        let real = reality.truth().unwrap().object_pose("milk").unwrap();
        assert!((real.translation.vector - truth.translation.vector).norm() < 1e-12);
        // Objects of other types enter the belief only as percepts, when
        // in view (obstacles the arm plans around), else stay unknown.
        for o in reality.belief().statics().objects() {
            let believed = reality.belief().object_pose(&o.name).unwrap();
            let real = reality.truth().unwrap().object_pose(&o.name).unwrap();
            let unknown = (believed.translation.z - UNKNOWN_POSE_Z).abs() < 1e-9;
            let off = (believed.translation.vector - real.translation.vector).norm();
            assert!(
                unknown || off > 1e-6,
                "seed {seed}: {} believed at the truth",
                o.name
            );
        }
        offsets.push(off);
    }
    // The percepts scatter as the noise model says (σ ≈ 4.4 cm per axis at 1.1 m).
    let mean = offsets.iter().sum::<f64>() / offsets.len() as f64;
    assert!((0.01..0.15).contains(&mean), "mean percept error {mean} m");
}

/// A scenario run with projection: every rollout works from the pose the
/// search perceived (the belief), in its fetching designator and in its
/// re-perception before grasping, never from the true pose.
#[test]
fn projection_rollouts_use_the_perceived_pose() {
    let mut scene = coarse_perception(common::breakfast());
    scene.transports.truncate(1); // the milk
    let truth = to_desig(&scene.initial.object_pose("milk").unwrap());
    let domain = Domain::new(scene).unwrap();
    let settings = ProjectionSettings {
        rollouts: 4,
        max_rollouts: 4,
        ..ProjectionSettings::default()
    };
    let mut checked = 0;
    for seed in [1, 2] {
        let run = run_scenario(
            &domain,
            RunOptions::new(seed).projecting(Some(settings.clone())),
        )
        .unwrap();
        // What the search perceived: the result of the searching task.
        let (search, _) = action_subtask(&run.tree, &TaskPath::root(), Some("searching"))
            .next()
            .expect("a searching task");
        let perceived: Pose = *search
            .result
            .as_ref()
            .and_then(|v| v.as_designator())
            .and_then(|d| d.get_pose("pose"))
            .expect("the search's result has a pose");
        let error = xy_distance(&perceived, &truth);
        assert!(
            error > 0.005,
            "seed {seed}: percept only {error} m off: the test cannot tell"
        );
        let record = run.projections.first().expect("a projection");
        assert!(!record.rollouts.is_empty());
        for rollout in &record.rollouts {
            let tree = rollout.tree.as_ref().expect("every rollout has a tree");
            let root = TaskPath::root();
            let fetches: Vec<_> = action_subtask(tree, &root, Some("fetching")).collect();
            assert_eq!(fetches.len(), 1);
            let given = object_pose(fetches[0].1).expect("fetching names the object's pose");
            assert!(
                xy_distance(&given, &perceived) < 1e-9,
                "seed {seed}: fetching from another pose"
            );
            // Re-perception in projection reads the belief world it was given.
            // The first pick-up of each rollout: after a failed lift the
            // object was let go where the lift left it, and later pick-ups
            // rightly name that pose.
            let picks: Vec<_> = action_subtask(tree, &root, Some("picking-up"))
                .take(1)
                .collect();
            for (_, pick) in &picks {
                let p = object_pose(pick).expect("picking-up names the object's pose");
                assert!(
                    xy_distance(&p, &perceived) < 1e-9,
                    "seed {seed}, rollout {}: picked at {p:?}, perceived {perceived:?}, truth {truth:?}",
                    rollout.index
                );
                assert!(xy_distance(&p, &truth) > 0.005);
                checked += 1;
            }
        }
    }
    assert!(checked > 0, "no rollout got to pick up");
}

/// The noise model is what keeps the belief from the truth: with every
/// sigma at zero the percept is the truth, so the tests above are not
/// passing by accident of how poses are compared.
#[test]
fn without_noise_the_percept_is_the_truth() {
    let mut scene = common::breakfast();
    scene.noise = NoiseModel {
        perception: prospect_fetch_deliver::noise::PerceptionNoise {
            position_sigma_m: 0.0,
            min_position_sigma_m: 0.0,
            yaw_sigma_rad: 0.0,
            axis_flip_probability: 0.0,
            ..Default::default()
        },
        ..NoiseModel::default()
    };
    let domain = Domain::new(scene.clone()).unwrap();
    let mut reality = SimulatedReality::new(
        scene.initial.fork(),
        domain.kinematics.clone(),
        scene.noise.clone(),
        scene.timing.clone(),
        3,
    );
    reality
        .navigate(BasePose {
            x: 0.4,
            y: 0.2,
            yaw: 0.0,
        })
        .unwrap();
    let truth = scene.initial.object_pose("milk").unwrap();
    let t = truth.translation;
    reality.look_at(Point3::new(t.x, t.y, t.z)).unwrap();
    reality.detect("milk").unwrap();
    let believed = reality.belief().object_pose("milk").unwrap();
    assert!((believed.translation.vector - truth.translation.vector).norm() < 1e-9);
}

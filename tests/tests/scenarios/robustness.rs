//! What makes a projected choice survive reality: key poses checked with a
//! margin for the expected error of perception and base placement, and
//! costmaps that offer only base poses where the parked robot is free.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::teleport::Teleporter;
use prospect_fetch_deliver::{Domain, ProjectionSettings};
use prospect_plan_core::FailureClass;

use crate::common;

/// Whether the right arm reaches a forward-pointing tool pose `d` metres in
/// front of the robot (at its start pose, arms parked) with `margin`.
fn reaches(domain: &Domain, d: f64, margin: f64) -> bool {
    let mut world = domain.scene.initial.fork();
    let mut t = Teleporter::new(world.statics().clone(), domain.kinematics.clone());
    t.ik_config.max_restarts = 100; // a crisp boundary: failures are geometry, not luck
    t.pose_margin_m = margin;
    t.park(&mut world).unwrap();
    let b = world.state().base;
    let base = Isometry3::from_parts(
        Translation3::new(b.x, b.y, 0.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, b.yaw),
    );
    let target = base * Isometry3::translation(d, -0.19, 0.9);
    t.move_arm(&mut world, "right", &[target], None, 7).is_ok()
}

#[test]
fn a_pose_margin_rejects_key_poses_at_the_edge_of_reach() {
    let domain = Domain::new(common::breakfast()).unwrap();
    let (mut lo, mut hi) = (0.6, 1.6);
    assert!(reaches(&domain, lo, 0.0), "{lo} m in front is reachable");
    assert!(!reaches(&domain, hi, 0.0), "{hi} m in front is not");
    for _ in 0..20 {
        let mid = 0.5 * (lo + hi);
        if reaches(&domain, mid, 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let edge = lo;
    assert!(reaches(&domain, edge - 0.02, 0.0));
    assert!(
        !reaches(&domain, edge - 0.02, 0.05),
        "2 cm inside the edge ({edge:.3} m) is not 5 cm inside it"
    );
    assert!(
        reaches(&domain, edge - 0.15, 0.05),
        "15 cm inside the edge ({edge:.3} m) survives a 5 cm margin"
    );
}

#[test]
fn projected_navigation_never_drives_into_collision() {
    // Costmaps offer only base poses where the parked robot touches nothing,
    // so in projection (no base error) no drive ends in collision; before
    // the footprint check, relocations of fetching often did.
    let domain = Domain::new(common::breakfast()).unwrap();
    let settings = ProjectionSettings {
        rollouts: 4,
        max_rollouts: 8,
        ..ProjectionSettings::default()
    };
    let mut navigations = 0;
    for seed in 1..=3 {
        let run = run_scenario(
            &domain,
            RunOptions::new(seed).projecting(Some(settings.clone())),
        )
        .unwrap();
        for record in &run.projections {
            for rollout in &record.rollouts {
                let tree = rollout.tree.as_ref().expect("a rollout tree");
                for node in tree.nodes() {
                    if node.name == "going" {
                        navigations += 1;
                    }
                    // Projection keeps a margin round the base goal: a goal
                    // within it fails with the margin in its details, which
                    // is not a drive into collision.
                    if let Some(f) = node.raised_failure()
                        && !f.details.extra.iter().any(|(k, _)| k == "margin")
                    {
                        assert_ne!(
                            f.class,
                            FailureClass::NavigationGoalInCollision,
                            "seed {seed}, rollout {}: {} {:?}",
                            rollout.index,
                            f.message,
                            f
                        );
                    }
                }
            }
        }
    }
    assert!(
        navigations > 20,
        "only {navigations} drives: the test cannot tell"
    );
}

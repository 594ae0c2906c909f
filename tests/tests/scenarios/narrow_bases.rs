//! Base locations where the free floor leaves only a narrow region to stand
//! in: the reachability map's draws must find it, as the exhaustive search
//! does (`tests/scenes/corner_bowl.toml`).

use prospect_fetch_deliver::ProjectionSettings;
use prospect_fetch_deliver::plans::projection_inputs;
use prospect_fetch_deliver::projected::{ProjectRequest, project};

use crate::common;

/// Regression: every rollout of the bowl's projection ended without a base
/// location. Its free pick bases form a region smaller than the spacing of
/// the map's samples, and most draws fall where the robot cannot stand: the
/// map gave up after as many draws as the ring, before any reached the
/// collision test of the parked robot.
#[test]
fn projection_finds_the_few_pick_bases_of_a_bowl_in_a_corner() {
    let domain = common::domain("corner_bowl");
    let scene = &domain.scene;
    let (obj, target) = projection_inputs(scene, "bowl").unwrap();
    for seed in 1..=3 {
        let record = project(
            &domain,
            &scene.initial.fork(),
            &obj,
            &target,
            ProjectRequest::new(&ProjectionSettings::default(), seed),
        );
        let p = record.chosen_parameters().unwrap_or_else(|| {
            panic!(
                "seed {seed}: none of {} rollouts picked and placed the bowl",
                record.rollouts.len()
            )
        });
        // The pick base stands within an arm's length of the bowl.
        let b = p.pick_base_pose();
        let at = scene.initial.object_pose("bowl").unwrap().translation;
        let reach = (b.x - at.x).hypot(b.y - at.y);
        assert!(
            reach < 1.2,
            "seed {seed}: pick base {b:?} is {reach} m away"
        );
    }
}

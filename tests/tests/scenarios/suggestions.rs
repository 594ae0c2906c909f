//! Reality follows the parameters of the rollout that projection chose.

use prospect_fetch_deliver::ProjectionSettings;
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_plan_core::derive_seed;

use crate::common;

/// Regression: the chosen rollout's place target was not suggested. When
/// its placing at the requested target failed and it placed at a target
/// nearby, reality stood at the rollout's place base and still placed at
/// the requested target first (`tests/scenes/nearby_target.toml`).
#[test]
fn reality_places_first_where_the_chosen_rollout_placed() {
    let domain = common::domain("nearby_target");
    let mut moved = 0;
    for i in 0..10 {
        let run = run_scenario(
            &domain,
            RunOptions::new(derive_seed(1, i)).projecting(Some(ProjectionSettings::default())),
        )
        .unwrap();
        for projection in &run.projections {
            let Some(target) = projection.chosen_parameters().and_then(|c| c.place_target) else {
                continue;
            };
            let requested = domain.scene.transport(&projection.object).unwrap().target;
            let (t, r) = (target.position, requested.translation);
            if (t[0] - r.x).hypot(t[1] - r.y) < 1e-9 {
                continue;
            }
            moved += 1;
            // The first placing of the object in reality.
            let first = run
                .tree
                .nodes()
                .iter()
                .filter(|n| n.name == "placing")
                .filter_map(|n| n.designator())
                .find(|d| {
                    d.get_designator("object")
                        .and_then(|o| o.get_symbol("name"))
                        == Some(projection.object.as_str())
                })
                .and_then(|d| d.get_designator("target")?.get_pose("pose").copied());
            assert_eq!(first, Some(target), "run {i}, {}", projection.object);
        }
    }
    assert!(
        moved > 0,
        "no chosen rollout placed away from the requested target"
    );
}

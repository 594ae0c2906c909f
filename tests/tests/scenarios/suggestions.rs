//! Reality follows the parameters of the rollout that projection chose.

use std::sync::Arc;

use prospect_fetch_deliver::scenario::{RunOptions, ScenarioRun, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings};
use prospect_plan_core::derive_seed;

use crate::common;

/// Run `i` of `domain`'s scenario with the default projection, its seed
/// derived from `seed`.
fn projected_run(domain: &Arc<Domain>, seed: u64, i: u64) -> ScenarioRun {
    run_scenario(
        domain,
        RunOptions::new(derive_seed(seed, i)).projecting(Some(ProjectionSettings::default())),
    )
    .unwrap()
}

/// Regression: the chosen rollout's place target was not suggested. When
/// its placing at the requested target failed and it placed at a target
/// nearby, reality stood at the rollout's place base and still placed at
/// the requested target first (`tests/scenes/nearby_target.toml`).
#[test]
fn reality_places_first_where_the_chosen_rollout_placed() {
    let domain = common::domain("nearby_target");
    let mut moved = 0;
    for i in 0..10 {
        let run = projected_run(&domain, 1, i);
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

/// The grasp turn of a round object is one of the parameters: where the
/// chosen rollout took the bowl's rim, reality takes it first, and places
/// it holding it so (`tests/scenes/corner_bowl.toml`, whose bowl stands in
/// a corner, reachable from few sides).
#[test]
fn reality_takes_a_round_object_at_the_chosen_grasp_turn() {
    let domain = common::domain("corner_bowl");
    let mut turned = 0;
    for i in 0..6 {
        let run = projected_run(&domain, 3, i);
        for projection in &run.projections {
            let Some(chosen) = projection.chosen_parameters() else {
                continue;
            };
            if chosen.grasp_turn == 0.0 {
                continue;
            }
            turned += 1;
            let first_turn = |action: &str| {
                run.tree
                    .nodes()
                    .iter()
                    .filter(|n| n.name == action)
                    .filter_map(|n| n.designator())
                    .find_map(|d| d.get_number("grasp-turn"))
            };
            assert_eq!(first_turn("picking-up"), Some(chosen.grasp_turn), "run {i}");
            // It places the bowl holding it as one of its pick-ups took it.
            let picked: Vec<f64> = run
                .tree
                .nodes()
                .iter()
                .filter(|n| n.name == "picking-up")
                .filter_map(|n| n.designator()?.get_number("grasp-turn"))
                .collect();
            let placed = first_turn("placing");
            assert!(
                placed.is_some_and(|t| picked.contains(&t)),
                "run {i}: placing's turn {placed:?}, picked at {picked:?}"
            );
        }
    }
    assert!(turned > 0, "no chosen rollout took the bowl at a turn");
}

/// Without noise, reality is projection's model, and its first try at the
/// chosen rollout's parameters does what the rollout did
/// (`tests/scenes/zero_noise_kitchen.toml`, `zero_noise_cup.toml`).
/// Regressions:
/// - where the chosen rollout stood, its robot had arrived with the torso
///   a pick-up elsewhere had raised; reality, driving there first with the
///   torso where searching left it, hit the counter with a shoulder. The
///   robot now drives to pick and place with its torso at the height for
///   the object or target;
/// - reality's IK drew its seed from reality's random stream, and found
///   an arm configuration that put the forearm on the counter where the
///   rollout's had not. Every arm motion's IK is now seeded alike.
#[test]
fn without_noise_reality_succeeds_at_the_first_try_where_the_rollout_did() {
    let mut projected = 0;
    for (scene, i) in ["zero_noise_kitchen", "zero_noise_cup"]
        .into_iter()
        .flat_map(|s| (0..3).map(move |i| (s, i)))
    {
        let domain = common::domain(scene);
        let run = projected_run(&domain, 1, i);
        for t in &run.transports {
            let Some(fidelity) = &t.fidelity else {
                continue;
            };
            projected += 1;
            assert!(
                fidelity.first_try_succeeded,
                "{scene} run {i}, {}: {:?}",
                t.object, fidelity.reality_failure
            );
        }
    }
    assert!(projected > 0, "no transport was projected");
}

//! Robots nobody here modelled, from their description files alone
//! (docs/adding-a-robot.md): TIAGo runs the breakfast experiment, and a
//! fixed-base Panda projects and executes a pick-and-place at a workbench.
//!
//! Both use the URDFs of the `example-robot-data` package as installed:
//! without `PROSPECT_EXAMPLE_ROBOT_DATA` the tests say so and check nothing,
//! unless `PROSPECT_REQUIRE_REFERENCES=1` (set by `./scripts/test`), which
//! makes the missing package a failure.

use std::path::PathBuf;

use prospect_fetch_deliver::experiment::{ExperimentConfig, run_experiment};
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};

/// A scene of `assets/scenes/`, or `None` (after saying why) when the
/// installed example-robot-data is not known.
fn installed_scene(name: &str) -> Option<Scene> {
    if std::env::var_os("PROSPECT_EXAMPLE_ROBOT_DATA").is_none() {
        assert!(
            std::env::var("PROSPECT_REQUIRE_REFERENCES").as_deref() != Ok("1"),
            "PROSPECT_EXAMPLE_ROBOT_DATA is not set and PROSPECT_REQUIRE_REFERENCES=1: \
             set it to the share folder of example-robot-data (./scripts/test does)"
        );
        eprintln!(
            "skipped: PROSPECT_EXAMPLE_ROBOT_DATA is not set (the {name} scene needs example-robot-data)"
        );
        return None;
    }
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/scenes")
        .join(format!("{name}.toml"));
    Some(Scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
}

#[test]
fn tiago_runs_the_breakfast_experiment() {
    let Some(scene) = installed_scene("breakfast_tiago") else {
        return;
    };
    let objects: Vec<String> = scene.transports.iter().map(|t| t.object.clone()).collect();
    let domain = Domain::new(scene).unwrap();
    let config = ExperimentConfig {
        runs: 6,
        seed: 2019,
        projection: ProjectionSettings::default(),
        reprojection: None,
    };
    let report = run_experiment(&domain, &config, &|| {}).unwrap();
    let (without, with) = (&report.without_projection, &report.with_projection);
    eprintln!(
        "TIAGo breakfast, {} runs: success {:.1}% without projection, {:.1}% with; failures per run {:.1} without, {:.1} with",
        config.runs,
        100.0 * without.success_rate.value,
        100.0 * with.success_rate.value,
        without.failures_per_run.value,
        with.failures_per_run.value
    );
    for (object, s) in &with.per_object {
        eprintln!(
            "  {object}: {:.0}% without projection, {:.0}% with",
            100.0 * without.per_object[object].success_rate.value,
            100.0 * s.success_rate.value
        );
    }
    for s in [without, with] {
        assert_eq!(s.success_rate.n, config.runs * objects.len());
        assert_eq!(s.per_object.len(), objects.len());
        assert!(s.failures_per_run.value.is_finite());
    }
    // Sane: with the Hey5 hand's palm grasps and grasp frames
    // (docs/adding-a-robot.md), TIAGo delivers about two thirds of the
    // transports either way over 200 runs (67% without projection, 70%
    // with). Before them it delivered 19% / 22%, never the cereal, the
    // bowl or the spoon: these bounds fail on that.
    for (name, s) in [("without", without), ("with", with)] {
        assert!(
            s.success_rate.value >= 0.4,
            "TIAGo delivered only {:.1}% {name} projection",
            100.0 * s.success_rate.value
        );
    }
    for object in &objects {
        let delivered = without.per_object[object].success_rate.value
            + with.per_object[object].success_rate.value;
        assert!(
            delivered > 0.0,
            "TIAGo never delivered the {object} in {} runs each way",
            config.runs
        );
    }
    // The one arm did all the work.
    for t in &report.first_with.transports {
        if t.success {
            assert_eq!(t.arm.as_deref(), Some("arm"), "{t:?}");
        }
    }
}

#[test]
fn panda_projects_a_pick_and_place_without_a_mobile_base() {
    let Some(scene) = installed_scene("panda_table") else {
        return;
    };
    assert!(scene.statics.robot().description().base.is_none());
    let domain = Domain::new(scene).unwrap();
    let scene = &domain.scene;
    let start = scene.initial.state().base;
    for object in ["cup", "spoon"] {
        let transport = scene.transport(object).unwrap();
        let o = scene.object(object).unwrap();
        let d = prospect_fetch_deliver::plans::transport_designator(transport, &o.object_type);
        let pose =
            prospect_fetch_deliver::pose::to_desig(&scene.initial.object_pose(object).unwrap());
        let obj = d
            .get_designator("object")
            .unwrap()
            .clone()
            .with("pose", pose);
        let record = prospect_fetch_deliver::projected::project(
            &domain,
            &scene.initial.fork(),
            &obj,
            d.get_designator("target").unwrap(),
            prospect_fetch_deliver::projected::ProjectRequest::new(
                &ProjectionSettings::default(),
                7,
            ),
        );
        let ok = record.succeeded();
        eprintln!(
            "Panda projection of {object}: {ok} of {} rollouts succeeded",
            record.rollouts.len()
        );
        let p = record
            .chosen_parameters()
            .unwrap_or_else(|| panic!("no rollout picked and placed the {object}"));
        // Without a mobile base it picks and places from where it stands.
        for b in [p.pick_base_pose(), p.place_base_pose()] {
            assert!(
                (b.x - start.x).abs() < 1e-9 && (b.y - start.y).abs() < 1e-9,
                "{object}: the base moved to {b:?}"
            );
        }
        assert_eq!(p.arm, "arm");
    }
}

#[test]
fn panda_executes_the_pick_and_place_in_simulated_reality() {
    let Some(scene) = installed_scene("panda_table") else {
        return;
    };
    let domain = Domain::new(scene).unwrap();
    let mut delivered = 0;
    let mut runs = 0;
    for seed in 1..=3 {
        let run = run_scenario(
            &domain,
            RunOptions::new(seed).projecting(Some(ProjectionSettings::default())),
        )
        .unwrap();
        assert_eq!(run.transports.len(), 2);
        for t in &run.transports {
            runs += 1;
            delivered += usize::from(t.success);
            // Never a drive: every failure is about grasping or placing.
            assert!(
                t.failure
                    .as_deref()
                    .is_none_or(|f| !f.contains("navigation")),
                "seed {seed}: {t:?}"
            );
        }
        let final_base = run.tree.nodes().len();
        assert!(final_base > 0);
    }
    eprintln!("Panda pick-and-place with projection: {delivered} of {runs} transports delivered");
    assert!(
        delivered * 2 >= runs,
        "only {delivered} of {runs} delivered"
    );
}

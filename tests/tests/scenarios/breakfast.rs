//! The breakfast scene end to end: scenario runs both ways, and a small
//! experiment in which projection pays.

use prospect_fetch_deliver::experiment::{ExperimentConfig, run_experiment};
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings};
use prospect_introspect::FailureStats;

use crate::common::{self, tasks};

const OBJECTS: [&str; 5] = ["milk", "cup", "breakfast_cereal", "bowl", "spoon"];

#[test]
fn every_object_is_attempted_in_order_both_ways() {
    let domain = Domain::new(common::breakfast()).unwrap();
    for seed in [1, 2] {
        for projection in [None, Some(ProjectionSettings::default())] {
            let projects = projection.is_some();
            let what = format!("seed {seed}, projection {projects}");
            let run = run_scenario(&domain, RunOptions::new(seed).projecting(projection)).unwrap();
            assert_eq!(run.seed, seed);
            assert_eq!(run.projection, projects);
            let objects: Vec<&str> = run.transports.iter().map(|t| t.object.as_str()).collect();
            assert_eq!(objects, OBJECTS, "{what}");
            // One transporting task per object, in the scene's order.
            let transporting = tasks(&run.tree, "action_subtask(_, transporting, T, A)", "T");
            assert_eq!(transporting.len(), OBJECTS.len(), "{what}");
            for (task, object) in transporting.iter().zip(OBJECTS) {
                let d = task.designator().unwrap();
                assert_eq!(
                    d.get_designator("object")
                        .and_then(|o| o.get_symbol("name")),
                    Some(object)
                );
            }
            let mut sim = 0.0;
            for t in &run.transports {
                assert_eq!(t.success, t.failure.is_none(), "{what}: {t:?}");
                assert!(t.collision_failures + t.reachability_failures <= t.all_failures);
                assert!(
                    t.sim_time_s.is_finite() && t.sim_time_s > 0.0,
                    "{what}: {t:?}"
                );
                if t.success {
                    assert!(t.arm.is_some() && t.grasp.is_some(), "{what}: {t:?}");
                }
                // Projection follows the search: a transport whose object was
                // not found was not projected.
                let searched = t.failure.as_deref() != Some("object-nowhere-to-be-found");
                assert_eq!(
                    t.projection.is_some(),
                    projects && searched,
                    "{what}: {t:?}"
                );
                if let Some(p) = &t.projection {
                    assert!(p.rollouts >= 1 && p.successful_rollouts <= p.rollouts);
                    assert_eq!(
                        p.chosen.is_some(),
                        p.successful_rollouts > 0,
                        "{what}: {p:?}"
                    );
                }
                sim += t.sim_time_s;
            }
            assert!(
                sim <= run.sim_time_s + 1e-6,
                "{what}: {sim} > {}",
                run.sim_time_s
            );
            // The counts agree with the task tree's failure statistics.
            let stats = FailureStats::from_trees([&run.tree]);
            let all: usize = run.transports.iter().map(|t| t.all_failures).sum();
            assert_eq!(all, stats.total, "{what}");
        }
    }
}

#[test]
fn projection_pays_in_a_small_experiment() {
    let domain = Domain::new(common::breakfast()).unwrap();
    let config = ExperimentConfig {
        runs: 20,
        seed: 2019,
        projection: ProjectionSettings::default(),
        reprojection: None,
    };
    let report = run_experiment(&domain, &config, &|| {}).unwrap();
    let (without, with) = (&report.without_projection, &report.with_projection);
    for s in [without, with] {
        assert_eq!(s.success_rate.n, 20 * OBJECTS.len());
        assert!((0.0..=1.0).contains(&s.success_rate.value));
        assert!(s.success_rate.ci_low <= s.success_rate.value);
        assert!(s.success_rate.value <= s.success_rate.ci_high);
        assert_eq!(s.per_object.len(), OBJECTS.len());
    }
    assert!(
        with.success_rate.value >= without.success_rate.value,
        "success with projection {} < without {}",
        with.success_rate.value,
        without.success_rate.value
    );
    assert!(
        with.failures_per_run.value <= without.failures_per_run.value,
        "failures per run with projection {} > without {}",
        with.failures_per_run.value,
        without.failures_per_run.value
    );
    assert!(with.projection_wall_ms_per_object.is_some());
    assert!(without.projection_wall_ms_per_object.is_none());
}

//! Determinism (issue 7): the same seed gives byte-identical JSON, wall
//! times aside, on a rayon pool of one thread and on a pool of two.

use std::sync::Arc;

use prospect_fetch_deliver::experiment::{ExperimentConfig, run_experiment};
use prospect_fetch_deliver::scenario::{RunOptions, ScenarioRun, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings};
use serde_json::{Value, json};

use crate::common::{self, without_wall_times};

/// Runs `f` on a rayon pool of `threads` threads.
fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// A projection's record and every rollout's task tree, as JSON, wall
/// times removed.
fn record_and_trees(r: &prospect_fetch_deliver::projected::ProjectionRecord) -> Value {
    let trees: Vec<Value> = r
        .rollouts
        .iter()
        .map(|x| serde_json::to_value(&x.tree).unwrap())
        .collect();
    without_wall_times(json!({ "record": r, "trees": trees }))
}

/// Everything a scenario run leaves, as JSON: the summary, the task tree,
/// every projection with every rollout's task tree (wall times included).
fn everything(run: &ScenarioRun) -> Value {
    let projections: Vec<Value> = run
        .projections
        .iter()
        .map(|p| {
            let trees: Vec<Value> = p
                .rollouts
                .iter()
                .map(|r| serde_json::to_value(&r.tree).unwrap())
                .collect();
            json!({ "record": p, "rollout_trees": trees })
        })
        .collect();
    json!({
        "run": run,
        "tree": run.tree,
        "projections": projections,
    })
}

fn breakfast() -> Arc<Domain> {
    Domain::new(common::breakfast()).unwrap()
}

/// Projection batches of 4 rollouts: with two threads they really run concurrently.
fn settings() -> ProjectionSettings {
    ProjectionSettings {
        rollouts: 4,
        max_rollouts: 8,
        ..ProjectionSettings::default()
    }
}

#[test]
fn a_scenario_run_is_the_same_on_one_thread_and_on_two() {
    let domain = breakfast();
    for (seed, projection) in [(5, true), (6, false)] {
        let json = |threads| {
            let run = on_threads(threads, || {
                run_scenario(
                    &domain,
                    RunOptions::new(seed).projecting(projection.then(settings)),
                )
                .unwrap()
            });
            let all = everything(&run);
            // Wall times are there (and differ), until they are removed.
            assert!(serde_json::to_string(&all).unwrap().contains("\"wall_ns\""));
            serde_json::to_string(&without_wall_times(all)).unwrap()
        };
        let (one, two) = (json(1), json(2));
        assert!(one.len() > 1000, "suspiciously little JSON: {one}");
        assert!(!one.contains("\"wall_ns\"") && !one.contains("\"wall_ms\""));
        if projection {
            assert!(one.contains("rollout_trees"));
        }
        assert!(
            one == two,
            "seed {seed}: the JSON differs between 1 and 2 threads"
        );
    }
}

#[test]
fn an_experiment_report_is_the_same_on_one_thread_and_on_two() {
    let domain = breakfast();
    let config = ExperimentConfig {
        runs: 2,
        seed: 11,
        projection: settings(),
        reprojection: Some((0.01, 0.5)),
    };
    let json = |threads| {
        let report = on_threads(threads, || {
            run_experiment(&domain, &config, &|| {}).unwrap()
        });
        serde_json::to_string(&without_wall_times(serde_json::to_value(&report).unwrap())).unwrap()
    };
    let (one, two) = (json(1), json(2));
    assert!(one.contains("with_projection") && one.contains("per_object"));
    assert!(
        one.contains("with_reprojection"),
        "the third way is reported"
    );
    assert!(
        one == two,
        "the experiment's JSON differs between 1 and 2 threads"
    );
}

/// Projection on the caller's pool, on a pool of its own of one thread
/// (every rollout on it), of two or of many: the record and the trees are
/// the same.
#[test]
fn a_projection_is_the_same_on_any_number_of_threads() {
    use prospect_fetch_deliver::plans::projection_inputs;
    use prospect_fetch_deliver::projected::{ProjectRequest, project};
    let domain = breakfast();
    let (object, target) = projection_inputs(&domain.scene, "breakfast_cereal").unwrap();
    let record = |settings: &ProjectionSettings, pool: Option<usize>| {
        let go = || {
            project(
                &domain,
                &domain.scene.initial,
                &object,
                &target,
                ProjectRequest::new(settings, 11),
            )
        };
        let r = match pool {
            Some(threads) => on_threads(threads, go),
            None => go(),
        };
        let threads: Vec<Option<usize>> = r.rollouts.iter().map(|x| x.wall_thread).collect();
        (record_and_trees(&r), threads)
    };
    let (expected, _) = record(&settings(), Some(1));
    for threads in [None, Some(1), Some(2), Some(64)] {
        let own = match threads {
            Some(n) => settings().with_threads(n).unwrap(),
            None => settings(),
        };
        let (got, ran_on) = record(&own, None);
        assert_eq!(got, expected, "threads {threads:?}");
        if threads == Some(1) {
            assert!(ran_on.iter().all(|t| *t == Some(0)), "{ran_on:?}");
        }
    }
}

#[test]
fn different_seeds_give_different_runs() {
    // Otherwise the tests above would pass on a run that ignores its seed.
    let domain = breakfast();
    let a = without_wall_times(everything(
        &run_scenario(&domain, RunOptions::new(5)).unwrap(),
    ));
    let b = without_wall_times(everything(
        &run_scenario(&domain, RunOptions::new(7)).unwrap(),
    ));
    assert_ne!(a, b);
}

//! Determinism (issue 7): the same seed gives byte-identical JSON, wall
//! times aside, on a rayon pool of one thread and on a pool of two.

use std::sync::Arc;

use prospect_fetch_deliver::experiment::{ExperimentConfig, run_experiment};
use prospect_fetch_deliver::scenario::{ScenarioRun, run_scenario};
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
                run_scenario(&domain, seed, projection.then(settings)).unwrap()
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

/// The rollout durations a domain remembers order the work, never the
/// result: a projection whose rollouts start in the opposite order (a
/// memory that says the last ones are the longest) gives the same record,
/// on one thread and on two.
#[test]
fn a_projection_is_the_same_whatever_order_its_rollouts_start_in() {
    use prospect_fetch_deliver::plans::projection_inputs;
    use prospect_fetch_deliver::projected::{first_batch_order, first_choices, project};
    let fresh = breakfast();
    let reordered = breakfast();
    let (object, target) = projection_inputs(&fresh.scene, "cup").unwrap();
    let four = ProjectionSettings {
        rollouts: 4,
        max_rollouts: 4,
        ..ProjectionSettings::default()
    };
    let seed = 3;
    assert_eq!(
        first_batch_order(&fresh, &object, &four, seed),
        vec![0, 1, 2, 3]
    );
    // Teach the second domain that the later a rollout, the longer it takes.
    let firsts = first_choices(&reordered, &object, seed);
    assert!(firsts.len() >= 4, "{firsts:?}");
    for (k, first) in firsts.iter().take(4).enumerate() {
        reordered
            .rollout_durations
            .record("cup", &Some(first.clone()), 10.0 * (k + 1) as f64);
    }
    assert_eq!(
        first_batch_order(&reordered, &object, &four, seed),
        vec![3, 2, 1, 0],
        "the memory reverses the order"
    );
    let record = |domain: &Arc<Domain>, threads| {
        let r = on_threads(threads, || {
            project(domain, &domain.scene.initial, &object, &target, &four, seed)
        });
        record_and_trees(&r)
    };
    let expected = record(&fresh, 1);
    // Each run starts from the reversed memory (a run records its own
    // durations).
    let taught = reordered.rollout_durations.snapshot();
    for threads in [1, 2] {
        reordered.rollout_durations.restore(&taught);
        assert_eq!(record(&reordered, threads), expected, "{threads} threads");
    }
}

/// Called from outside any pool, a projection runs on the calling thread
/// and its helpers; capped to one thread, on the calling thread alone.
/// Either way the record and the trees are those of a one-thread pool.
#[test]
fn a_projection_is_the_same_on_the_calling_thread_and_its_helpers() {
    use prospect_fetch_deliver::plans::projection_inputs;
    use prospect_fetch_deliver::projected::project;
    let domain = breakfast();
    let (object, target) = projection_inputs(&domain.scene, "breakfast_cereal").unwrap();
    let record = |settings: &ProjectionSettings, pool: Option<usize>| {
        let go = || {
            project(
                &domain,
                &domain.scene.initial,
                &object,
                &target,
                settings,
                11,
            )
        };
        let r = match pool {
            Some(threads) => on_threads(threads, go),
            None => go(),
        };
        let on_caller = r
            .rollouts
            .iter()
            .filter(|x| x.wall_thread.is_none())
            .count();
        (record_and_trees(&r), on_caller)
    };
    let (expected, _) = record(&settings(), Some(1));
    for threads in [None, Some(1), Some(2), Some(64)] {
        let capped = ProjectionSettings {
            threads,
            ..settings()
        };
        let (got, on_caller) = record(&capped, None);
        assert_eq!(got, expected, "threads {threads:?}");
        // Which thread ran what depends on timing, but with one thread the
        // caller runs them all.
        if threads == Some(1) {
            let all = got["record"]["rollouts"].as_array().map_or(0, Vec::len);
            assert_eq!(on_caller, all, "one thread: every rollout on the caller");
        }
    }
    // The first projection here ran inside a one-thread pool; the helpers
    // are still sized by the global pool.
    assert_eq!(
        prospect_fetch_deliver::rollout_workers::threads(),
        rayon::current_num_threads()
    );
}

#[test]
fn different_seeds_give_different_runs() {
    // Otherwise the tests above would pass on a run that ignores its seed.
    let domain = breakfast();
    let a = without_wall_times(everything(&run_scenario(&domain, 5, None).unwrap()));
    let b = without_wall_times(everything(&run_scenario(&domain, 7, None).unwrap()));
    assert_ne!(a, b);
}

/// Fetch attempts computed apart and grafted (issue 4: a long rollout's
/// attempts run ahead on a core with nothing else to do) leave every
/// record and tree as running them in place does: every attempt after the
/// first computed apart on the calling thread (`Always`), and computed
/// ahead by the helpers where they are idle (`OnIdleCores`, from outside
/// any pool), against none (`Off`), for every object and several seeds.
#[test]
fn fetch_attempts_computed_apart_change_nothing() {
    use prospect_fetch_deliver::attempts_ahead::{AttemptsAhead, attempts_grafted};
    use prospect_fetch_deliver::plans::projection_inputs;
    use prospect_fetch_deliver::projected::project;
    let domain = breakfast();
    let mut grafted_somewhere = false;
    for name in ["milk", "cup", "breakfast_cereal", "bowl", "spoon"] {
        let (object, target) = projection_inputs(&domain.scene, name).unwrap();
        for seed in [1, 2, 3] {
            let record = |attempts_ahead, threads| {
                let settings = ProjectionSettings {
                    rollouts: 4,
                    max_rollouts: 4,
                    threads,
                    attempts_ahead,
                    ..ProjectionSettings::default()
                };
                let r = project(
                    &domain,
                    &domain.scene.initial,
                    &object,
                    &target,
                    &settings,
                    seed,
                );
                record_and_trees(&r)
            };
            let expected = record(AttemptsAhead::Off, Some(1));
            let before = attempts_grafted();
            assert_eq!(
                record(AttemptsAhead::Always, Some(1)),
                expected,
                "{name}, seed {seed}: every attempt apart"
            );
            grafted_somewhere |= attempts_grafted() > before;
            assert_eq!(
                record(AttemptsAhead::OnIdleCores, None),
                expected,
                "{name}, seed {seed}: attempts ahead on idle cores"
            );
        }
    }
    assert!(grafted_somewhere, "no attempt computed apart was grafted");
}

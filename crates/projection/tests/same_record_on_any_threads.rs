//! The record (outcomes, parameters, costs, choice) is a function of the
//! inputs: the same on 1, 2 and 4 threads, in the caller's pool or in the
//! options' pool.

use std::sync::Arc;

use prospect_projection::{ProjectionOptions, ProjectionRecord, project};

use crate::fixtures::{Fork, belief, cost_x, decisions, fetch, program, read_x};

fn projection(options: &ProjectionOptions) -> ProjectionRecord<f64> {
    let program = program();
    // No relocations: a rollout succeeds iff its first location is free,
    // so some rollouts fail and some succeed.
    let belief = belief(0);
    project(
        &program,
        options,
        11,
        |id| Fork::for_rollout(&belief, id),
        fetch,
        read_x,
        cost_x,
    )
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

#[test]
fn one_two_and_four_threads_give_the_same_record() {
    let options = ProjectionOptions {
        batch: 8,
        max_rollouts: 8,
        ..Default::default()
    };
    let records: Vec<_> = [1, 2, 4]
        .into_iter()
        .map(|n| pool(n).install(|| projection(&options)))
        .collect();
    let first = decisions(&records[0]);
    assert!(
        records[0].rollouts.iter().any(|r| r.outcome.is_success()),
        "{first:?}"
    );
    assert!(
        records[0].rollouts.iter().any(|r| !r.outcome.is_success()),
        "{first:?}"
    );
    for r in &records[1..] {
        assert_eq!(decisions(r), first);
    }
    // The chosen rollout is the cheapest successful one.
    let chosen = records[0].chosen_rollout().unwrap();
    assert_eq!(chosen.parameters, Some(5.0));
}

#[test]
fn rollouts_run_in_the_pool_of_the_options_or_of_the_caller() {
    let four = Arc::new(pool(4));
    let options = ProjectionOptions {
        pool: Some(four.clone()),
        ..Default::default()
    };
    let in_options = projection(&options);
    assert!(
        in_options
            .rollouts
            .iter()
            .all(|r| r.wall_thread.is_some_and(|t| t < 4))
    );
    let in_caller = pool(2).install(|| projection(&ProjectionOptions::default()));
    assert!(
        in_caller
            .rollouts
            .iter()
            .all(|r| r.wall_thread.is_some_and(|t| t < 2))
    );
    assert_eq!(decisions(&in_options), decisions(&in_caller));
    // Rollouts are listed by index.
    let indices: Vec<usize> = in_caller.rollouts.iter().map(|r| r.index).collect();
    assert_eq!(indices, (0..indices.len()).collect::<Vec<_>>());
}

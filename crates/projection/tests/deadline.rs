//! The deadline: the first batch always runs in full; no batch starts after
//! the deadline; rollouts of a later batch not started by then are
//! recorded as not run and never chosen.

use std::sync::Arc;
use std::time::Duration;

use prospect_projection::{ProjectionOptions, RolloutOutcome, project};

use crate::fixtures::{Fork, belief, cost_x, fetch, program, read_x};

#[test]
fn a_deadline_of_zero_runs_only_the_first_batch() {
    let program = program();
    let belief = belief(0);
    let options = ProjectionOptions {
        deadline: Some(Duration::ZERO),
        ..Default::default()
    };
    // Nothing succeeds: without the deadline, four batches would run.
    let blocked = project(
        &program,
        &options,
        5,
        |id| Fork {
            blocked_below: 100.0,
            ..Fork::for_rollout(&belief, id)
        },
        fetch,
        read_x,
        cost_x,
    );
    assert_eq!(blocked.rollouts.len(), 4);
    assert_eq!(blocked.chosen, None);
    assert!(blocked.ranked.is_empty());
    assert!(
        blocked
            .rollouts
            .iter()
            .all(|r| matches!(r.outcome, RolloutOutcome::Failed { .. }))
    );
    // One rollout of the first batch succeeds: it is chosen, and only it.
    let one = project(
        &program,
        &options,
        5,
        |id| Fork {
            blocked_below: if id.index == 2 { -1.0 } else { 100.0 },
            ..Fork::for_rollout(&belief, id)
        },
        fetch,
        read_x,
        cost_x,
    );
    assert_eq!(one.chosen, Some(2));
    assert_eq!(one.ranked, [2]);
}

#[test]
fn rollouts_of_a_later_batch_not_started_by_the_deadline_are_not_run() {
    let program = program();
    let belief = belief(0);
    let one_thread = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap(),
    );
    let options = ProjectionOptions {
        deadline: Some(Duration::from_millis(300)),
        pool: Some(one_thread),
        ..Default::default()
    };
    // The first batch fails at once; rollout 4, the first of the second
    // batch, takes past the deadline, so on one thread 5..8 start late.
    let record = project(
        &program,
        &options,
        5,
        |id| {
            if id.index == 4 {
                std::thread::sleep(Duration::from_millis(600));
            }
            Fork {
                blocked_below: if id.index >= 5 { -1.0 } else { 100.0 },
                ..Fork::for_rollout(&belief, id)
            }
        },
        fetch,
        read_x,
        cost_x,
    );
    let outcomes: Vec<&str> = record.rollouts.iter().map(|r| r.outcome.name()).collect();
    assert_eq!(
        outcomes,
        [
            "failed", "failed", "failed", "failed", "failed", "not-run", "not-run", "not-run"
        ]
    );
    // Rollouts 5..8 would have succeeded; none ran, none is chosen.
    assert_eq!(record.chosen, None);
    // A rollout that did not run has no parameters, tree, cost or time.
    let skipped = &record.rollouts[5];
    assert!(skipped.parameters.is_none() && skipped.tree.is_none() && skipped.cost.is_none());
    assert_eq!((skipped.sim_time.0, skipped.failures.total), (0, 0));
}

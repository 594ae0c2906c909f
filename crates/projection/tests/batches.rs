//! Batches: another batch runs while none has succeeded, up to the
//! maximum; the last batch is cut to fit.

use prospect_projection::{ProjectionOptions, RolloutOutcome, project};

use crate::fixtures::{Fork, belief, cost_x, fetch, program, read_x};

/// Rollouts below `first_free` are blocked everywhere.
fn run(first_free: usize, batch: usize, max_rollouts: usize) -> Vec<(usize, bool)> {
    let program = program();
    let belief = belief(0);
    let record = project(
        &program,
        &ProjectionOptions {
            batch,
            max_rollouts,
            ..Default::default()
        },
        3,
        |id| Fork {
            blocked_below: if id.index < first_free { 100.0 } else { -1.0 },
            ..Fork::for_rollout(&belief, id)
        },
        fetch,
        read_x,
        cost_x,
    );
    if let Some(c) = record.chosen {
        assert!(c >= first_free);
        assert_eq!(record.rollouts[c].outcome, RolloutOutcome::Succeeded);
    }
    record
        .rollouts
        .iter()
        .map(|r| (r.index, r.outcome.is_success()))
        .collect()
}

#[test]
fn the_first_batch_with_a_success_is_the_last() {
    // Rollouts 0..6 fail: batch 0 (0..4) has no success, batch 1 (4..8) has
    // two; no third batch.
    let r = run(6, 4, 16);
    assert_eq!(r.len(), 8);
    let successes: Vec<usize> = r.iter().filter(|x| x.1).map(|x| x.0).collect();
    assert_eq!(successes, [6, 7]);
}

#[test]
fn one_success_in_the_first_batch_stops_there() {
    assert_eq!(run(3, 4, 16).len(), 4);
}

#[test]
fn batches_stop_at_max_rollouts_and_the_last_is_cut() {
    // Nothing succeeds: 4 + 4 + 2 rollouts.
    let r = run(usize::MAX, 4, 10);
    assert_eq!(r.len(), 10);
    assert!(r.iter().all(|x| !x.1));
}

#[test]
fn zero_counts_as_one() {
    assert_eq!(run(usize::MAX, 0, 0).len(), 1);
    assert_eq!(run(usize::MAX, 0, 3).len(), 3);
}

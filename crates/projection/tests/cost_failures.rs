//! The cost function: NaN or a panic makes a rollout not chosen, with the
//! reason; infinite costs rank last; equal costs rank by index.

use prospect_projection::{ProjectionOptions, ProjectionRecord, Rollout, project};

use crate::fixtures::{Fork, belief, fetch, program, read_x};

fn priced(cost: impl Fn(&Rollout<f64>) -> f64) -> ProjectionRecord<f64> {
    let program = program();
    let belief = belief(0);
    project(
        &program,
        &ProjectionOptions {
            batch: 4,
            max_rollouts: 8,
            ..Default::default()
        },
        9,
        |id| Fork {
            blocked_below: -1.0,
            ..Fork::for_rollout(&belief, id)
        },
        fetch,
        read_x,
        cost,
    )
}

#[test]
fn nan_and_panicking_costs_are_not_chosen() {
    let record = priced(|r| match r.index {
        0 => f64::NAN,
        1 => panic!("no price for rollout 1"),
        2 => f64::INFINITY,
        _ => 7.0,
    });
    let outcomes: Vec<String> = record
        .rollouts
        .iter()
        .map(|r| r.outcome.to_string())
        .collect();
    assert_eq!(
        outcomes,
        [
            "cost-failed: the cost function returned NaN",
            "cost-failed: the cost function panicked: no price for rollout 1",
            "succeeded",
            "succeeded",
        ]
    );
    // The failed ones keep their parameters, have no cost, are not ranked.
    assert!(record.rollouts[0].parameters.is_some());
    assert_eq!(record.rollouts[0].cost, None);
    assert_eq!(record.ranked, [3, 2]);
    assert_eq!(record.chosen, Some(3));
}

#[test]
fn a_batch_whose_every_cost_fails_is_followed_by_another() {
    let record = priced(|r| if r.index < 4 { f64::NAN } else { 1.0 });
    assert_eq!(record.rollouts.len(), 8);
    // Equal costs: by index.
    assert_eq!(record.ranked, [4, 5, 6, 7]);
    assert_eq!(record.chosen, Some(4));
}

//! A rollout whose fork, plan or parameter reader panics is recorded as
//! panicked, with the message; the other rollouts go on.

use prospect_designators::Designator;
use prospect_plan_core::TaskTree;
use prospect_projection::{ProjectionOptions, RolloutOutcome, project};

use crate::fixtures::{Fork, belief, cost_x, fetch_designator, program, read_x};

#[test]
fn panics_in_the_fork_the_plan_and_the_reader_are_isolated() {
    let program = program();
    let belief = belief(0);
    let record = pool().install(|| {
        project(
            &program,
            &ProjectionOptions {
                batch: 5,
                max_rollouts: 5,
                ..Default::default()
            },
            1,
            |id| {
                if id.index == 1 {
                    panic!("fork {} failed", id.index);
                }
                Fork {
                    blocked_below: -1.0,
                    panic_in_plan: id.index == 2,
                    ..Fork::for_rollout(&belief, id)
                }
            },
            |ctx, id| {
                let mark = id.index == 3;
                async move {
                    if mark {
                        ctx.perform(Designator::action("marking")).await?;
                    }
                    ctx.perform(fetch_designator(None)).await
                }
            },
            |tree: &TaskTree| {
                if tree.nodes().iter().any(|n| n.name == "marking") {
                    panic!("the reader does not know marking");
                }
                read_x(tree)
            },
            cost_x,
        )
    });
    let outcomes: Vec<String> = record
        .rollouts
        .iter()
        .map(|r| r.outcome.to_string())
        .collect();
    assert_eq!(outcomes[0], "succeeded");
    assert_eq!(outcomes[1], "panicked: fork 1 failed");
    assert!(
        outcomes[2].starts_with("panicked: navigating: a bug at x ="),
        "{}",
        outcomes[2]
    );
    assert_eq!(
        outcomes[3],
        "panicked: the parameter reader panicked: the reader does not know marking"
    );
    assert_eq!(outcomes[4], "succeeded");
    // The reader's panic keeps the rollout's tree.
    assert!(record.rollouts[3].tree.is_some());
    assert!(record.rollouts[1].tree.is_none());
    assert_eq!(record.ranked.len(), 2);
    assert!(matches!(
        record.rollouts[2].outcome,
        RolloutOutcome::Panicked { .. }
    ));
}

fn pool() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
}

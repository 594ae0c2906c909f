//! Benchmarks of introspection over a 10,000-node task tree.
//!
//! Run with `cargo bench -p prospect-introspect --bench queries`.

use divan::Bencher;
use prospect_designators::{Designator, Kind};
use prospect_introspect::{action_subtask, query};
use prospect_plan_core::{NodeId, TaskPath, TaskTree, TaskTreeBuilder, Timestamp};

fn main() {
    divan::main();
}

/// 50 transports, each a fetching with 50 navigating/picking-up pairs and
/// a delivering with 49 navigating/placing pairs: 10,051 tasks.
fn tree() -> TaskTree {
    let t = Timestamp::default();
    let mut b = TaskTreeBuilder::new("top-level", t, None);
    let add = |b: &mut TaskTreeBuilder, parent: NodeId, ty: &str| {
        let d = Designator::action(ty).with("object", Designator::object("milk"));
        let id = b.create(parent, ty, Some(Kind::Action), ty, Some(d), t);
        b.start(id, t);
        b.succeed(id, None, t);
        id
    };
    for _ in 0..50 {
        let tr = add(&mut b, NodeId::ROOT, "transporting");
        let f = add(&mut b, tr, "fetching");
        for _ in 0..50 {
            add(&mut b, f, "navigating");
            add(&mut b, f, "picking-up");
        }
        let d = add(&mut b, tr, "delivering");
        for _ in 0..49 {
            add(&mut b, d, "navigating");
            add(&mut b, d, "placing");
        }
    }
    let tree = b.finish();
    assert_eq!(tree.len(), 10_051);
    tree
}

/// The typed `action_subtask(/, picking-up, T, A)` over the whole tree.
#[divan::bench]
fn action_subtask_whole_tree(bencher: Bencher) {
    let tree = tree();
    let root = TaskPath::root();
    bencher.bench(|| action_subtask(&tree, &root, Some("picking-up")).count());
}

/// The typed `action_subtask` below one transporting task (path lookup).
#[divan::bench]
fn action_subtask_subtree(bencher: Bencher) {
    let tree = tree();
    let sub = TaskPath::new("transporting#25/fetching");
    bencher.bench(|| action_subtask(&tree, &sub, Some("picking-up")).count());
}

/// The textual query of the issue, parsed and evaluated.
#[divan::bench]
fn query_text_whole_tree(bencher: Bencher) {
    let tree = tree();
    bencher.bench(|| {
        query(
            &tree,
            "action_subtask(P, picking-up, T, A), task_outcome(T, succeeded)",
        )
        .map(|a| a.rows.len())
    });
}

/// Only the first goal of the query.
#[divan::bench]
fn query_text_one_goal(bencher: Bencher) {
    let tree = tree();
    bencher.bench(|| query(&tree, "action_subtask(P, picking-up, T, A)").map(|a| a.rows.len()));
}

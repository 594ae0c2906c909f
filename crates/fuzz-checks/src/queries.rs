//! The query language of crates/introspect.

use std::fmt::Write;
use std::sync::OnceLock;
use std::time::Duration;

use prospect_designators::{Designator, Kind};
use prospect_introspect::parse_query;
use prospect_plan_core::{
    Failure, FailureClass, NodeId, SimTime, TaskTree, TaskTreeBuilder, Timestamp,
};

/// Queries with more goals than this are parsed but not evaluated: a
/// conjunction of `k` unconstrained goals has up to `nodes^k` answers, which
/// is the query's meaning, not a bug.
const MAX_EVAL_GOALS: usize = 4;

/// Checks the query language on `data`: any text either parses or is an
/// `IntrospectError`, never a panic; a parsed query has at least one goal;
/// a query of at most 4 goals evaluates over a small transport task tree
/// without a panic, and every answer prints. (Queries have no printer, so
/// there is no round trip.) Bytes that are not UTF-8 are no input.
///
/// # Panics
///
/// If parsing, evaluating or printing panics, or a parsed query has no goal.
pub fn query(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(q) = parse_query(text) else {
        return;
    };
    assert!(!q.goals.is_empty(), "a parsed query has at least one goal");
    if q.goals.len() > MAX_EVAL_GOALS {
        return;
    }
    let answers = q.eval(tree());
    let mut out = String::new();
    for binding in answers.rows.iter().flatten() {
        let _ = write!(out, "{binding} ");
    }
}

/// The task tree the queries run over, built once per process (it never
/// changes): transporting / fetching (navigating failed, navigating#2,
/// picking-up failed with an IK residual, picking-up#2) / delivering.
fn tree() -> &'static TaskTree {
    static TREE: OnceLock<TaskTree> = OnceLock::new();
    TREE.get_or_init(|| {
        let at = |s: u64| Timestamp {
            sim: SimTime::default().after(Duration::from_secs(s)),
            wall_ns: s * 1000,
        };
        let milk = || Designator::object("milk");
        let mut b = TaskTreeBuilder::new("top-level", at(0), None);
        let action = |b: &mut TaskTreeBuilder, parent, name: &str, d: Designator, t| {
            let id = b.create(parent, name, Some(Kind::Action), name, Some(d), t);
            b.start(id, t);
            id
        };
        let tr = action(
            &mut b,
            NodeId::ROOT,
            "transporting",
            Designator::action("transporting").with("object", milk()),
            at(0),
        );
        let fe = action(
            &mut b,
            tr,
            "fetching",
            Designator::action("fetching").with("object", milk()),
            at(1),
        );
        let nav = action(
            &mut b,
            fe,
            "navigating",
            Designator::action("navigating"),
            at(1),
        );
        b.fail(
            nav,
            Failure::new(
                FailureClass::NavigationGoalInCollision,
                "base hits the counter",
            )
            .with_collision("base_link", "sink_area"),
            at(2),
        );
        let nav2 = action(
            &mut b,
            fe,
            "navigating",
            Designator::action("navigating"),
            at(2),
        );
        b.succeed(nav2, None, at(3));
        let pick = action(
            &mut b,
            fe,
            "picking-up",
            Designator::action("picking-up").with("arm", "left"),
            at(3),
        );
        b.set_grounded(
            pick,
            Designator::action("picking-up")
                .with("arm", "left")
                .with("grasp", "top"),
        );
        b.fail(
            pick,
            Failure::new(FailureClass::ManipulationPoseUnreachable, "no IK solution")
                .with_ik_residual(0.04),
            at(4),
        );
        let pick2 = action(
            &mut b,
            fe,
            "picking-up",
            Designator::action("picking-up").with("arm", "right"),
            at(4),
        );
        b.succeed(pick2, None, at(5));
        b.succeed(fe, None, at(5));
        let de = action(
            &mut b,
            tr,
            "delivering",
            Designator::action("delivering").with("object", milk()),
            at(5),
        );
        b.succeed(de, None, at(7));
        b.succeed(tr, None, at(7));
        b.succeed(NodeId::ROOT, None, at(7));
        b.finish()
    })
}

//! Property test: random compositions of seq, par, pursue, try_in_order and
//! try_all over timed leaves agree with a small model of CRAM's semantics
//! (outcome and simulated duration), and every task tree is well formed.

use proptest::prelude::*;
use prospect_designators::{Designator, Value};
use prospect_plan_core::{
    Ctx, PlanResult, RunConfig, Status, TaskTree, par, pursue, seq, try_all, try_in_order,
};

use crate::fixtures::{Log, mv, program};

#[derive(Debug, Clone)]
enum Node {
    Leaf { secs: u32, fail: bool },
    Op(&'static str, Vec<Node>),
}

/// (succeeded, simulated seconds until the node finishes).
fn model(n: &Node) -> (bool, u32) {
    match n {
        Node::Leaf { secs, fail } => (!fail, *secs),
        Node::Op(op, kids) => {
            let r: Vec<(bool, u32)> = kids.iter().map(model).collect();
            match *op {
                "seq" => {
                    let mut t = 0;
                    for (ok, d) in r {
                        t += d;
                        if !ok {
                            return (false, t);
                        }
                    }
                    (true, t)
                }
                "try-in-order" => {
                    let mut t = 0;
                    for (ok, d) in r {
                        t += d;
                        if ok {
                            return (true, t);
                        }
                    }
                    (false, t)
                }
                "par" => match r.iter().filter(|(ok, _)| !ok).map(|(_, d)| *d).min() {
                    Some(t) => (false, t),
                    None => (true, r.iter().map(|(_, d)| *d).max().unwrap_or(0)),
                },
                "pursue" => {
                    let first = r.iter().enumerate().min_by_key(|(i, (_, d))| (*d, *i));
                    first.map_or((false, 0), |(_, x)| *x)
                }
                "try-all" => match r.iter().filter(|(ok, _)| *ok).map(|(_, d)| *d).min() {
                    Some(t) => (true, t),
                    None => (false, r.iter().map(|(_, d)| *d).max().unwrap_or(0)),
                },
                _ => unreachable!(),
            }
        }
    }
}

fn to_designator(n: &Node) -> Designator {
    match n {
        Node::Leaf { secs, fail } => {
            let d = mv("leaf", f64::from(*secs));
            if *fail {
                d.with("fail", "manipulation-goal-not-reached")
            } else {
                d
            }
        }
        Node::Op(op, kids) => Designator::action(op).with(
            "children",
            Value::List(kids.iter().map(|k| to_designator(k).into()).collect()),
        ),
    }
}

async fn composite(ctx: Ctx<Log>, d: Designator) -> PlanResult {
    let kids: Vec<Designator> = d
        .get("children")
        .and_then(Value::as_list)
        .unwrap_or(&[])
        .iter()
        .filter_map(|v| v.as_designator().cloned())
        .collect();
    let futs: Vec<_> = kids.into_iter().map(|k| ctx.perform(k)).collect();
    match d.type_name().unwrap() {
        "seq" => seq(futs).await.map(|_| None),
        "par" => par(futs).await.map(|_| None),
        "pursue" => pursue(futs).await,
        "try-in-order" => try_in_order(futs).await,
        "try-all" => try_all(futs).await,
        other => unreachable!("{other}"),
    }
}

fn node() -> impl Strategy<Value = Node> {
    let leaf =
        (1u32..5, prop::bool::weighted(0.3)).prop_map(|(secs, fail)| Node::Leaf { secs, fail });
    leaf.prop_recursive(3, 24, 4, |inner| {
        (
            prop::sample::select(vec!["seq", "par", "pursue", "try-in-order", "try-all"]),
            prop::collection::vec(inner, 1..4),
        )
            .prop_map(|(op, kids)| Node::Op(op, kids))
    })
}

fn check_well_formed(tree: &TaskTree) -> Result<(), TestCaseError> {
    for n in tree.nodes() {
        prop_assert!(n.status.is_completed(), "{} is {}", n.path, n.status);
        prop_assert_eq!(
            n.failure.is_some(),
            n.status == Status::Failed,
            "{}",
            n.path
        );
        let (start, end) = (n.started.unwrap().sim, n.ended.unwrap().sim);
        prop_assert!(start <= end);
        if let Some(p) = n.parent.and_then(|p| tree.get(p)) {
            prop_assert!(
                p.started.unwrap().sim <= start && end <= p.ended.unwrap().sim,
                "{}",
                n.path
            );
            prop_assert!(n.path.is_within(&p.path));
            if p.status == Status::Succeeded && n.status == Status::Failed {
                // Only alternatives may fail under a successful parent.
                let op = p.designator().and_then(|d| d.type_name()).unwrap_or("");
                prop_assert!(
                    matches!(op, "try-in-order" | "try-all"),
                    "{} under {}",
                    n.path,
                    op
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn compositions_agree_with_the_model(root in node()) {
        let p = program(|plans, _| {
            for op in ["seq", "par", "pursue", "try-in-order", "try-all"] {
                plans.register_action(op, composite);
            }
        });
        let d = to_designator(&root);
        let r = p.run(Log::new(), RunConfig::default(), |ctx| async move { ctx.perform(d).await }).unwrap();
        let (ok, secs) = model(&root);
        prop_assert_eq!(r.outcome.is_ok(), ok, "{}", r.tree);
        prop_assert_eq!(r.end.sim.as_secs_f64(), f64::from(secs), "{}", r.tree);
        check_well_formed(&r.tree)?;
    }
}

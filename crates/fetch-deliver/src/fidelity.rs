//! The fidelity of projection: whether reality's first try with the
//! projected parameters succeeded, and when it did not, whether projection
//! had foreseen the failure reality raised.
//!
//! Reality's first try of a transport is, in fetching, every task before the
//! first `picking-up` and that pick-up itself (the drive to the first base
//! location, the look, the re-perception), and in delivering every task
//! before the first `placing` and that placing. It succeeded when both
//! first pick-up and first placing succeeded and no task before them failed.
//! When it did not, the failure is the first failed motion of the first try
//! (the most specific class), and it was *foreseen* when the chosen rollout
//! raised a failure of that class too.

use std::collections::BTreeMap;

use prospect_introspect::Estimate;
use prospect_plan_core::{FailureClass, NodeId, Status, TaskNode, TaskTree};
use serde::Serialize;

/// How one projected transport fared in reality.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransportFidelity {
    /// Reality's first pick-up and first placing, with the projected
    /// parameters, succeeded, and nothing before them failed.
    pub first_try_succeeded: bool,
    /// When not: the class of the first failed motion of the first try.
    pub reality_failure: Option<FailureClass>,
    /// Whether the chosen rollout raised a failure of that class too.
    pub foreseen: bool,
}

/// The fidelity of the transport task `transport` of `tree`, against the
/// task tree of the rollout its projection chose.
pub fn transport_fidelity(
    tree: &TaskTree,
    transport: &TaskNode,
    chosen: &TaskTree,
) -> TransportFidelity {
    let mut failure = None;
    let mut succeeded = true;
    for (stage, key) in [("fetching", "picking-up"), ("delivering", "placing")] {
        let Some(stage) = child_named(tree, transport, stage) else {
            succeeded = false;
            break;
        };
        let mut reached_key = false;
        for &id in &stage.children {
            let Some(task) = tree.get(id) else { continue };
            if task.status == Status::Failed {
                succeeded = false;
                failure = failure.or_else(|| first_failed_leaf(tree, task.id));
            }
            if task.name == key {
                reached_key = true;
                break;
            }
        }
        if !reached_key {
            succeeded = false;
        }
        if !succeeded {
            break;
        }
    }
    let foreseen = failure.is_some_and(|class| {
        chosen
            .nodes()
            .iter()
            .any(|n| n.failure.as_ref().is_some_and(|f| f.class == class))
    });
    TransportFidelity {
        first_try_succeeded: succeeded,
        reality_failure: if succeeded { None } else { failure },
        foreseen,
    }
}

fn child_named<'t>(tree: &'t TaskTree, parent: &TaskNode, name: &str) -> Option<&'t TaskNode> {
    parent
        .children
        .iter()
        .filter_map(|&id| tree.get(id))
        .find(|n| n.name == name)
}

/// The class of the first failed task below (or at) `id` that has no failed
/// child: the most specific failure, as the motion raised it.
fn first_failed_leaf(tree: &TaskTree, id: NodeId) -> Option<FailureClass> {
    let node = tree.get(id)?;
    if node.status != Status::Failed {
        return None;
    }
    node.children
        .iter()
        .find_map(|&c| first_failed_leaf(tree, c))
        .or_else(|| node.failure.as_ref().map(|f| f.class))
}

/// The fidelity of many projected transports.
#[derive(Debug, Clone, Serialize)]
pub struct FidelitySummary {
    /// Projected transports whose projection chose parameters.
    pub transports: usize,
    /// The share of them whose first try in reality succeeded.
    pub first_try_success_rate: Estimate,
    /// For the others: how often reality's failure was of each class that
    /// the chosen rollout had not raised (by class name).
    pub unforeseen: BTreeMap<String, usize>,
    /// How many of the others failed with a class the chosen rollout had
    /// raised too.
    pub foreseen: usize,
}

impl FidelitySummary {
    /// The summary of `fidelities`.
    ///
    /// ```
    /// use prospect_fetch_deliver::fidelity::{FidelitySummary, TransportFidelity};
    /// use prospect_plan_core::FailureClass;
    /// let ok = TransportFidelity { first_try_succeeded: true, reality_failure: None, foreseen: false };
    /// let slip = TransportFidelity {
    ///     first_try_succeeded: false,
    ///     reality_failure: Some(FailureClass::GripperClosedCompletely),
    ///     foreseen: false,
    /// };
    /// let s = FidelitySummary::of([&ok, &ok, &ok, &slip]);
    /// assert_eq!(s.transports, 4);
    /// assert!((s.first_try_success_rate.value - 0.75).abs() < 1e-12);
    /// assert_eq!(s.unforeseen["gripper-closed-completely"], 1);
    /// ```
    pub fn of<'a>(fidelities: impl IntoIterator<Item = &'a TransportFidelity>) -> FidelitySummary {
        let (mut transports, mut succeeded, mut foreseen) = (0, 0, 0);
        let mut unforeseen = BTreeMap::new();
        for f in fidelities {
            transports += 1;
            if f.first_try_succeeded {
                succeeded += 1;
            } else if f.foreseen {
                foreseen += 1;
            } else {
                let name = f.reality_failure.map_or("none", |c| c.name());
                *unforeseen.entry(name.to_owned()).or_insert(0) += 1;
            }
        }
        FidelitySummary {
            transports,
            first_try_success_rate: Estimate::proportion(succeeded, transports),
            unforeseen,
            foreseen,
        }
    }
}

//! Failure statistics over task trees, for the experiment tables.

use std::collections::BTreeMap;

use prospect_plan_core::{FailureClass, TaskNode, TaskPath, TaskTree};
use serde::Serialize;

/// Counts of failures over one or more task trees. Each failure is counted
/// once, at the task that raised it (not again at the tasks it propagated
/// through); handled failures count too.
///
/// The object of a failure is the `type` of the `object` designator of the
/// nearest task at or above the failing one that has one; `"-"` if none.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct FailureStats {
    /// Trees counted.
    pub trees: usize,
    /// Failures counted.
    pub total: usize,
    /// By failure class: the paper's in the paper's order, then a
    /// domain's classes (serialized by name, as all classes).
    pub by_class: BTreeMap<FailureClass, usize>,
    /// By the type of the action it happened in: the nearest action task
    /// at or above the task that raised it (a motion's failure counts for
    /// the action that performed the motion).
    pub by_action: BTreeMap<String, usize>,
    /// By object type.
    pub by_object: BTreeMap<String, usize>,
    /// By object type, then class.
    pub by_object_class: BTreeMap<String, BTreeMap<FailureClass, usize>>,
}

fn action_of_failure(tree: &TaskTree, node: &TaskNode) -> String {
    let mut n = Some(node);
    while let Some(task) = n {
        if task.is_action() {
            return task.name.clone();
        }
        n = task.parent.and_then(|p| tree.get(p));
    }
    node.name.clone()
}

fn object_of(tree: &TaskTree, node: &TaskNode) -> String {
    let mut n = Some(node);
    while let Some(task) = n {
        if let Some(t) = task
            .designator()
            .and_then(|d| d.get_designator("object"))
            .and_then(|o| o.type_name())
        {
            return t.to_owned();
        }
        n = task.parent.and_then(|p| tree.get(p));
    }
    "-".to_owned()
}

impl FailureStats {
    /// The statistics of `trees`.
    pub fn from_trees<'a>(trees: impl IntoIterator<Item = &'a TaskTree>) -> Self {
        let mut s = FailureStats::default();
        for t in trees {
            s.add_tree(t);
        }
        s
    }

    /// Adds the failures of `tree`.
    pub fn add_tree(&mut self, tree: &TaskTree) {
        self.add_subtree(tree, &TaskPath::root());
    }

    /// Adds the failures raised in the subtree of `tree` at `subtree` (the
    /// task there and every task below it).
    pub fn add_subtree(&mut self, tree: &TaskTree, subtree: &TaskPath) {
        self.trees += 1;
        for node in tree.nodes().iter().filter(|n| n.path.is_within(subtree)) {
            let Some(f) = node.raised_failure() else {
                continue;
            };
            if f.class == FailureClass::Composite {
                continue; // its causes were counted where they were raised
            }
            let object = object_of(tree, node);
            self.total += 1;
            *self.by_class.entry(f.class).or_default() += 1;
            *self
                .by_action
                .entry(action_of_failure(tree, node))
                .or_default() += 1;
            *self.by_object.entry(object.clone()).or_default() += 1;
            *self
                .by_object_class
                .entry(object)
                .or_default()
                .entry(f.class)
                .or_default() += 1;
        }
    }

    /// The number of failures whose class is `class` or below it (e.g. all
    /// [`Navigation`](FailureClass::Navigation) failures, a domain's
    /// classes below it included).
    pub fn count_is_a(&self, class: FailureClass) -> usize {
        self.by_class
            .iter()
            .filter(|(c, _)| c.is_a(class))
            .map(|(_, n)| n)
            .sum()
    }

    /// The failures of `object` whose class is `class` or below it.
    pub fn count_object_is_a(&self, object: &str, class: FailureClass) -> usize {
        self.by_object_class
            .get(object)
            .map(|m| {
                m.iter()
                    .filter(|(c, _)| c.is_a(class))
                    .map(|(_, n)| n)
                    .sum()
            })
            .unwrap_or(0)
    }

    /// Adds the counts of `other`.
    pub fn merge(&mut self, other: &FailureStats) {
        self.trees += other.trees;
        self.total += other.total;
        for (c, n) in &other.by_class {
            *self.by_class.entry(*c).or_default() += n;
        }
        for (a, n) in &other.by_action {
            *self.by_action.entry(a.clone()).or_default() += n;
        }
        for (o, n) in &other.by_object {
            *self.by_object.entry(o.clone()).or_default() += n;
        }
        for (o, m) in &other.by_object_class {
            let e = self.by_object_class.entry(o.clone()).or_default();
            for (c, n) in m {
                *e.entry(*c).or_default() += n;
            }
        }
    }
}

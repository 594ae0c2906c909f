//! The task tree: every task of a run with its path, status, designators,
//! failure and times. A plain value: `Send`, cheap to clone, serde.

use std::sync::Arc;

use prospect_designators::{Designator, Kind, Value};
use serde::{Deserialize, Serialize};

use crate::task_path::split_segment;
use crate::{Failure, Status, TaskPath, Timestamp};

/// The index of a task in its tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct NodeId(pub u32);

impl NodeId {
    /// The root task of every tree.
    pub const ROOT: NodeId = NodeId(0);

    /// The index as `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskNode {
    /// Its index in the tree.
    pub id: NodeId,
    /// The parent task (`None` for the root).
    pub parent: Option<NodeId>,
    /// The child tasks, in creation order.
    pub children: Vec<NodeId>,
    /// The name: the action or motion type for performed designators, the
    /// given name for other tasks.
    pub name: String,
    /// 1-based index among the siblings of the same name.
    pub index: u32,
    /// The unique path.
    pub path: TaskPath,
    /// The kind of the performed designator, or `None` for tasks that are
    /// not the performance of a designator (the root, named sub-tasks).
    pub kind: Option<Kind>,
    /// The name of the plan that ran the task (the registered plan's name).
    pub plan: String,
    /// The status.
    pub status: Status,
    /// The designator as given to `perform`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub given: Option<Designator>,
    /// The designator as grounded by the reasoning rules (what the plan
    /// actually ran with), if rules apply to it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grounded: Option<Designator>,
    /// The failure the task ended with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<Failure>,
    /// The value the task returned, if it succeeded with one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub result: Option<Value>,
    /// When the task was created.
    pub created: Timestamp,
    /// When it started running.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub started: Option<Timestamp>,
    /// When it succeeded, failed or evaporated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ended: Option<Timestamp>,
}

impl TaskNode {
    /// The effective designator: grounded if rules grounded it, else as
    /// given.
    pub fn designator(&self) -> Option<&Designator> {
        self.grounded.as_ref().or(self.given.as_ref())
    }

    /// Whether this task performed an action designator.
    pub fn is_action(&self) -> bool {
        self.kind == Some(Kind::Action)
    }

    /// Whether the failure of this task was raised here rather than
    /// propagated from a child.
    pub fn raised_failure(&self) -> Option<&Failure> {
        self.failure
            .as_ref()
            .filter(|f| f.origin.as_ref().is_none_or(|o| *o == self.path))
    }
}

/// The task tree of one run: a plain value, `Send + Sync`, cloned by
/// sharing.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskTree {
    nodes: Arc<Vec<TaskNode>>,
}

#[derive(Serialize)]
struct TreeRef<'a> {
    nodes: &'a [TaskNode],
}

#[derive(Deserialize)]
struct TreeOwned {
    nodes: Vec<TaskNode>,
}

impl Serialize for TaskTree {
    /// `{"nodes": [...]}`, in creation order.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        TreeRef { nodes: &self.nodes }.serialize(s)
    }
}

impl<'de> Deserialize<'de> for TaskTree {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let t = TreeOwned::deserialize(d)?;
        if t.nodes.iter().enumerate().any(|(i, n)| n.id.index() != i) {
            return Err(serde::de::Error::custom(
                "task tree node ids must equal their positions",
            ));
        }
        Ok(TaskTree::from_nodes(t.nodes))
    }
}

impl TaskTree {
    /// A tree of the given nodes. Node `i` must have id `i`, node 0 is the
    /// root, and parents come before children (as the recorder makes them).
    pub fn from_nodes(nodes: Vec<TaskNode>) -> Self {
        TaskTree {
            nodes: Arc::new(nodes),
        }
    }

    /// All nodes, in creation order (the root first).
    pub fn nodes(&self) -> &[TaskNode] {
        &self.nodes
    }

    /// The nodes, if this is the only handle on them (no clone of the tree
    /// is alive); otherwise the tree back.
    ///
    /// ```
    /// # use prospect_plan_core::TaskTree;
    /// let tree = TaskTree::from_nodes(Vec::new());
    /// let copy = tree.clone();
    /// let tree = tree.into_nodes().unwrap_err(); // `copy` shares them
    /// drop(copy);
    /// assert!(tree.into_nodes().is_ok());
    /// ```
    pub fn into_nodes(self) -> Result<Vec<TaskNode>, TaskTree> {
        Arc::try_unwrap(self.nodes).map_err(|nodes| TaskTree { nodes })
    }

    /// The number of tasks, the root included.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the tree has no tasks at all (not even a root).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The root task.
    pub fn root(&self) -> Option<&TaskNode> {
        self.nodes.first()
    }

    /// The task `id`.
    pub fn get(&self, id: NodeId) -> Option<&TaskNode> {
        self.nodes.get(id.index())
    }

    /// The task at `path`, found by walking down from the root.
    pub fn find(&self, path: &TaskPath) -> Option<&TaskNode> {
        let mut node = self.root()?;
        for seg in path.segments() {
            let (name, index) = split_segment(seg);
            node = node
                .children
                .iter()
                .filter_map(|c| self.get(*c))
                .find(|c| c.name == name && c.index == index)?;
        }
        Some(node)
    }

    /// The tasks strictly below `id`, depth first, children in creation
    /// order.
    pub fn descendants(&self, id: NodeId) -> Descendants<'_> {
        let mut stack = Vec::new();
        if let Some(n) = self.get(id) {
            stack.extend(n.children.iter().rev().copied());
        }
        Descendants { tree: self, stack }
    }

    /// The children of `id` that come before it, nearest first.
    pub fn previous_siblings(&self, id: NodeId) -> impl Iterator<Item = &TaskNode> {
        self.siblings(id, true)
    }

    /// The children of `id`'s parent that come after it, nearest first.
    pub fn next_siblings(&self, id: NodeId) -> impl Iterator<Item = &TaskNode> {
        self.siblings(id, false)
    }

    fn siblings(&self, id: NodeId, before: bool) -> impl Iterator<Item = &TaskNode> {
        let children: &[NodeId] = self
            .get(id)
            .and_then(|n| n.parent)
            .and_then(|p| self.get(p))
            .map(|p| p.children.as_slice())
            .unwrap_or(&[]);
        let pos = children.iter().position(|c| *c == id).unwrap_or(0);
        let (head, tail) = children.split_at(pos);
        let tail = tail.get(1..).unwrap_or(&[]);
        let it: Box<dyn Iterator<Item = &NodeId>> = if before {
            Box::new(head.iter().rev())
        } else {
            Box::new(tail.iter())
        };
        it.filter_map(move |c| self.get(*c))
    }

    /// The tree as indented text, one task per line (the same as `{}`).
    pub fn to_text(&self) -> String {
        self.to_string()
    }
}

/// Iterator over the descendants of a task, depth first.
#[derive(Debug)]
pub struct Descendants<'t> {
    tree: &'t TaskTree,
    stack: Vec<NodeId>,
}

impl<'t> Iterator for Descendants<'t> {
    type Item = &'t TaskNode;
    fn next(&mut self) -> Option<&'t TaskNode> {
        let id = self.stack.pop()?;
        let node = self.tree.get(id)?;
        self.stack.extend(node.children.iter().rev().copied());
        Some(node)
    }
}

impl std::fmt::Display for TaskTree {
    /// ```text
    /// top-level  succeeded  0.000–3.500 s
    ///   transporting  succeeded  0.000–3.500 s  (an action (type transporting) ...)
    ///     navigating  failed  0.000–1.000 s  (an action ...)  ! navigation-goal-in-collision ...
    /// ```
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let Some(root) = self.root() else {
            return Ok(());
        };
        let mut stack = vec![(root.id, 0usize)];
        while let Some((id, depth)) = stack.pop() {
            let Some(n) = self.get(id) else { continue };
            for _ in 0..depth {
                f.write_str("  ")?;
            }
            f.write_str(&n.name)?;
            if n.index > 1 {
                write!(f, "#{}", n.index)?;
            }
            write!(f, "  {}", n.status)?;
            let start = n.started.unwrap_or(n.created).sim.as_secs_f64();
            match n.ended {
                Some(e) => write!(f, "  {start:.3}–{:.3} s", e.sim.as_secs_f64())?,
                None => write!(f, "  {start:.3}– s")?,
            }
            if let Some(d) = n.designator() {
                write!(f, "  {d}")?;
            }
            if let Some(fail) = n.raised_failure() {
                write!(f, "  ! {fail}")?;
            }
            f.write_str("\n")?;
            for c in n.children.iter().rev() {
                stack.push((*c, depth + 1));
            }
        }
        Ok(())
    }
}

//! The one observer interface that every recorder of task status uses.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

use crate::{NodeId, Status, TaskNode, Timestamp};

/// Told about every status change of every task of a run, in order, as
/// BehaviorTree.CPP's `TreeObserver`.
///
/// `prev` is `None` when the task is created (its status is then
/// [`Status::Created`]). The node is the state after the change, so a
/// recorder can read its path, designators and failure. Recorders (JSON,
/// MCAP, console) implement this one trait. A run without observer pays
/// nothing for the interface.
pub trait Observer {
    /// One status change.
    fn on_status(&mut self, time: Timestamp, node: &TaskNode, prev: Option<Status>, new: Status);
}

/// One recorded status change.
#[derive(Debug, Clone, PartialEq)]
pub struct StatusChange {
    /// When it happened.
    pub time: Timestamp,
    /// Which task.
    pub node: NodeId,
    /// Its path.
    pub path: String,
    /// The status before (`None` at creation).
    pub prev: Option<Status>,
    /// The status after.
    pub new: Status,
}

/// An observer that keeps every status change in a shared log: handy for
/// tests (clone the handle before giving the observer to the run).
#[derive(Debug, Clone, Default)]
pub struct StatusLog {
    changes: Rc<RefCell<Vec<StatusChange>>>,
}

impl StatusLog {
    /// The changes recorded so far.
    pub fn changes(&self) -> Vec<StatusChange> {
        self.changes.borrow().clone()
    }

    /// The changes as `path: prev -> new` lines, for readable assertions.
    pub fn lines(&self) -> Vec<String> {
        self.changes
            .borrow()
            .iter()
            .map(|c| {
                let prev = c.prev.map_or("-", Status::as_str);
                format!(
                    "{}: {prev} -> {}",
                    if c.path.is_empty() { "/" } else { &c.path },
                    c.new
                )
            })
            .collect()
    }
}

impl Observer for StatusLog {
    fn on_status(&mut self, time: Timestamp, node: &TaskNode, prev: Option<Status>, new: Status) {
        self.changes.borrow_mut().push(StatusChange {
            time,
            node: node.id,
            path: node.path.as_str().to_owned(),
            prev,
            new,
        });
    }
}

/// How often each task (by path) reached each status, as
/// BehaviorTree.CPP's `TreeObserver`: handy in tests ("navigating failed
/// twice"). Clone the handle before giving the observer to the run.
#[derive(Debug, Clone, Default)]
pub struct StatusCounts {
    counts: Rc<RefCell<BTreeMap<String, BTreeMap<Status, usize>>>>,
}

impl StatusCounts {
    /// How often the task at `path` (`""` for the root) reached `status`.
    pub fn count(&self, path: &str, status: Status) -> usize {
        self.counts
            .borrow()
            .get(path)
            .and_then(|m| m.get(&status))
            .copied()
            .unwrap_or(0)
    }

    /// How many tasks whose name (last path segment without `#k`) is
    /// `name` reached `status`.
    pub fn count_named(&self, name: &str, status: Status) -> usize {
        self.counts
            .borrow()
            .iter()
            .filter(|(path, _)| {
                let last = path.rsplit('/').next().unwrap_or("");
                crate::split_segment(last).0 == name
            })
            .filter_map(|(_, m)| m.get(&status))
            .sum()
    }
}

impl Observer for StatusCounts {
    fn on_status(&mut self, _time: Timestamp, node: &TaskNode, _prev: Option<Status>, new: Status) {
        *self
            .counts
            .borrow_mut()
            .entry(node.path.as_str().to_owned())
            .or_default()
            .entry(new)
            .or_default() += 1;
    }
}

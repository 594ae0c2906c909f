//! The task-tree builder that records a run and tells the observer.

use prospect_designators::{Designator, Kind, Value};

use crate::{Failure, NodeId, Observer, Status, TaskNode, TaskPath, TaskTree, Timestamp};

/// Builds a task tree one status change at a time and forwards every change
/// to the observer. The executor uses it; tests and benchmarks of other
/// crates may use it to build trees by hand.
///
/// Transitions that make no sense (finishing a task twice, starting a
/// finished one) are ignored, so a tree never shows an impossible history.
///
/// ```
/// use prospect_designators::{Designator, Kind};
/// use prospect_plan_core::{Failure, FailureClass, NodeId, Status, TaskTreeBuilder, Timestamp};
///
/// let t = Timestamp::default();
/// let mut b = TaskTreeBuilder::new("top-level", t, None);
/// let nav = b.create(NodeId::ROOT, "navigating", Some(Kind::Action), "navigating",
///                    Some(Designator::action("navigating")), t);
/// b.start(nav, t);
/// b.fail(nav, Failure::new(FailureClass::NavigationGoalInCollision, ""), t);
/// let nav2 = b.create(NodeId::ROOT, "navigating", Some(Kind::Action), "navigating", None, t);
/// b.start(nav2, t);
/// b.succeed(nav2, None, t);
/// b.succeed(NodeId::ROOT, None, t);
/// let tree = b.finish();
/// assert_eq!(tree.get(nav2).unwrap().path.as_str(), "navigating#2");
/// assert_eq!(tree.get(nav).unwrap().status, Status::Failed);
/// ```
pub struct TaskTreeBuilder {
    pub(crate) nodes: Vec<TaskNode>,
    observer: Option<Box<dyn Observer>>,
}

impl std::fmt::Debug for TaskTreeBuilder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TaskTreeBuilder")
            .field("nodes", &self.nodes.len())
            .field("observed", &self.observer.is_some())
            .finish()
    }
}

impl TaskTreeBuilder {
    /// A tree whose root task `root_name` is created and running at `time`.
    pub fn new(root_name: &str, time: Timestamp, observer: Option<Box<dyn Observer>>) -> Self {
        let mut b = TaskTreeBuilder {
            nodes: Vec::with_capacity(64),
            observer,
        };
        b.nodes.push(TaskNode {
            id: NodeId::ROOT,
            parent: None,
            children: Vec::new(),
            name: root_name.to_owned(),
            index: 1,
            path: TaskPath::root(),
            kind: None,
            plan: root_name.to_owned(),
            status: Status::Created,
            given: None,
            grounded: None,
            failure: None,
            result: None,
            created: time,
            started: None,
            ended: None,
        });
        b.notify(NodeId::ROOT, time, None, Status::Created);
        b.start(NodeId::ROOT, time);
        b
    }

    pub(crate) fn notify(
        &mut self,
        id: NodeId,
        time: Timestamp,
        prev: Option<Status>,
        new: Status,
    ) {
        if let Some(obs) = &mut self.observer
            && let Some(node) = self.nodes.get(id.index())
        {
            obs.on_status(time, node, prev, new);
        }
    }

    /// The task `id` as recorded so far.
    pub fn node(&self, id: NodeId) -> Option<&TaskNode> {
        self.nodes.get(id.index())
    }

    /// Creates a task under `parent` (status created). Its path gets `#k`
    /// if it is the *k*-th child of `parent` named `name`.
    pub fn create(
        &mut self,
        parent: NodeId,
        name: &str,
        kind: Option<Kind>,
        plan: &str,
        given: Option<Designator>,
        time: Timestamp,
    ) -> NodeId {
        let id = NodeId(u32::try_from(self.nodes.len()).unwrap_or(u32::MAX));
        let (index, path) = match self.nodes.get(parent.index()) {
            Some(p) => {
                // The latest sibling of the same name has the highest index;
                // repeated siblings are usually adjacent, so this is short.
                let index = p
                    .children
                    .iter()
                    .rev()
                    .filter_map(|c| self.nodes.get(c.index()))
                    .find(|c| c.name == name)
                    .map_or(1, |c| c.index.saturating_add(1));
                (index, p.path.child(name, index))
            }
            None => (1, TaskPath::root().child(name, 1)),
        };
        self.nodes.push(TaskNode {
            id,
            parent: Some(parent),
            children: Vec::new(),
            name: name.to_owned(),
            index,
            path,
            kind,
            plan: plan.to_owned(),
            status: Status::Created,
            given,
            grounded: None,
            failure: None,
            result: None,
            created: time,
            started: None,
            ended: None,
        });
        if let Some(p) = self.nodes.get_mut(parent.index()) {
            p.children.push(id);
        }
        self.notify(id, time, None, Status::Created);
        id
    }

    fn transition(&mut self, id: NodeId, new: Status, time: Timestamp) -> bool {
        let Some(node) = self.nodes.get_mut(id.index()) else {
            return false;
        };
        let prev = node.status;
        let allowed = match new {
            Status::Running => matches!(prev, Status::Created | Status::Suspended),
            Status::Suspended => prev == Status::Running,
            Status::Succeeded | Status::Failed | Status::Evaporated => !prev.is_completed(),
            Status::Created => false,
        };
        if !allowed {
            return false;
        }
        node.status = new;
        match new {
            Status::Running if node.started.is_none() => node.started = Some(time),
            s if s.is_completed() => node.ended = Some(time),
            _ => {}
        }
        self.notify(id, time, Some(prev), new);
        true
    }

    /// Starts the task.
    pub fn start(&mut self, id: NodeId, time: Timestamp) {
        self.transition(id, Status::Running, time);
    }

    /// Records the grounded designator the task runs with.
    pub fn set_grounded(&mut self, id: NodeId, grounded: Designator) {
        if let Some(n) = self.nodes.get_mut(id.index()) {
            n.grounded = Some(grounded);
        }
    }

    /// The task succeeded, returning `result`.
    pub fn succeed(&mut self, id: NodeId, result: Option<Value>, time: Timestamp) {
        if let Some(n) = self.nodes.get_mut(id.index())
            && !n.status.is_completed()
        {
            n.result = result;
        }
        self.transition(id, Status::Succeeded, time);
    }

    /// The task failed with `failure`; a failure without origin gets this
    /// task's path as its origin.
    pub fn fail(&mut self, id: NodeId, mut failure: Failure, time: Timestamp) -> Failure {
        if let Some(n) = self.nodes.get_mut(id.index())
            && !n.status.is_completed()
        {
            if failure.origin.is_none() {
                failure.origin = Some(n.path.clone());
            }
            n.failure = Some(failure.clone());
        }
        self.transition(id, Status::Failed, time);
        failure
    }

    /// The task evaporated (its future was dropped before it finished).
    pub fn evaporate(&mut self, id: NodeId, time: Timestamp) {
        self.transition(id, Status::Evaporated, time);
    }

    /// A copy of the tree as recorded so far.
    pub fn snapshot(&self) -> TaskTree {
        TaskTree::from_nodes(self.nodes.clone())
    }

    /// The finished tree (the observer is dropped).
    pub fn finish(self) -> TaskTree {
        TaskTree::from_nodes(self.nodes)
    }
}

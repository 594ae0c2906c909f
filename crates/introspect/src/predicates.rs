//! The paper's task-tree predicates as a typed API.
//!
//! Each function answers one predicate of the paper's Table III. The
//! Prolog originals enumerate bindings; here an enumerating predicate is an
//! iterator and a functional one returns its value. Subtrees are given by
//! path; a subtree's tasks are the tasks strictly below it.

use prospect_designators::Designator;
use prospect_plan_core::{Failure, Status, TaskNode, TaskPath, TaskTree, Timestamp};

/// `task(SubtreePath, Task)`: every task below `subtree`, depth first; with
/// `None`, every task of the tree (the root included).
pub fn task<'t>(
    tree: &'t TaskTree,
    subtree: Option<&TaskPath>,
) -> Box<dyn Iterator<Item = &'t TaskNode> + 't> {
    match subtree {
        None => Box::new(tree.nodes().iter()),
        Some(p) => match tree.find(p) {
            Some(n) => Box::new(tree.descendants(n.id)),
            None => Box::new(std::iter::empty()),
        },
    }
}

/// `task_path(Task, Path)`.
pub fn task_path(task: &TaskNode) -> &TaskPath {
    &task.path
}

/// `task_outcome(Task, Outcome)`.
pub fn task_outcome(task: &TaskNode) -> Status {
    task.status
}

/// `task_failure(Task, Failure)`: the failure a failed task ended with.
pub fn task_failure(task: &TaskNode) -> Option<&Failure> {
    task.failure
        .as_ref()
        .filter(|_| task.status == Status::Failed)
}

/// `task_created_at(Task, Time)`.
pub fn task_created_at(task: &TaskNode) -> Timestamp {
    task.created
}

/// `task_started_at(Task, Time)`.
pub fn task_started_at(task: &TaskNode) -> Option<Timestamp> {
    task.started
}

/// `task_ended_at(Task, Time)`.
pub fn task_ended_at(task: &TaskNode) -> Option<Timestamp> {
    task.ended
}

/// `action_subtask(SubtreePath, ActionType, Task, Action)`: every task
/// below `subtree` that performed an action designator (of
/// `action_type`, if given), with its action designator *as grounded*
/// (as given if no rule grounded it).
///
/// ```
/// # use prospect_designators::{Designator, Kind};
/// # use prospect_plan_core::{NodeId, TaskPath, TaskTreeBuilder, Timestamp};
/// use prospect_introspect::action_subtask;
/// # let t = Timestamp::default();
/// # let mut b = TaskTreeBuilder::new("top-level", t, None);
/// # let f = b.create(NodeId::ROOT, "fetching", Some(Kind::Action), "fetching", Some(Designator::action("fetching")), t);
/// # b.create(f, "picking-up", Some(Kind::Action), "picking-up", Some(Designator::action("picking-up").with("arm", "left")), t);
/// # let tree = b.finish();
/// let picks: Vec<_> = action_subtask(&tree, &TaskPath::new("fetching"), Some("picking-up")).collect();
/// assert_eq!(picks[0].1.get_symbol("arm"), Some("left"));
/// ```
pub fn action_subtask<'t, 'a>(
    tree: &'t TaskTree,
    subtree: &'a TaskPath,
    action_type: Option<&'a str>,
) -> impl Iterator<Item = (&'t TaskNode, &'t Designator)> + 'a
where
    't: 'a,
{
    task(tree, Some(subtree)).filter_map(move |n| action_of(n, action_type).map(|d| (n, d)))
}

/// The action designator of `task`, if it performed one of `action_type`
/// (any type if `None`).
pub fn action_of<'t>(task: &'t TaskNode, action_type: Option<&str>) -> Option<&'t Designator> {
    if !task.is_action() || action_type.is_some_and(|t| task.name != t) {
        return None;
    }
    task.designator()
}

/// `action_task_previous_sibling(SubtreePath, Task, ActionType, PrevTask)`:
/// the nearest earlier sibling of `task` that performed an action of
/// `action_type` (e.g. the navigation that last preceded a pick-up).
pub fn action_task_previous_sibling<'t>(
    tree: &'t TaskTree,
    subtree: &TaskPath,
    task: &TaskNode,
    action_type: &str,
) -> Option<&'t TaskNode> {
    if !task.path.is_within(subtree) {
        return None;
    }
    tree.previous_siblings(task.id)
        .find(|s| action_of(s, Some(action_type)).is_some())
}

/// `action_task_next_sibling(SubtreePath, Task, ActionType, NextTask)`: the
/// nearest later sibling of `task` that performed an action of
/// `action_type`.
pub fn action_task_next_sibling<'t>(
    tree: &'t TaskTree,
    subtree: &TaskPath,
    task: &TaskNode,
    action_type: &str,
) -> Option<&'t TaskNode> {
    if !task.path.is_within(subtree) {
        return None;
    }
    tree.next_siblings(task.id)
        .find(|s| action_of(s, Some(action_type)).is_some())
}

/// The last action task (by start time, then creation) below `subtree`:
/// "what was the last action I was trying to perform?".
pub fn last_action<'t>(tree: &'t TaskTree, subtree: &TaskPath) -> Option<&'t TaskNode> {
    action_subtask(tree, subtree, None)
        .map(|(n, _)| n)
        .max_by_key(|n| (n.started.unwrap_or(n.created).sim, n.id))
}

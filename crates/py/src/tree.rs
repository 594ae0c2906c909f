//! `prospect.TaskTree`, `prospect.Task` and `prospect.Failure`: the task
//! tree of a run or rollout, the paper's introspection predicates over it
//! (crates/introspect) and its query language.
//!
//! A `Task` is a handle into its tree (shared, read-only); its designators
//! are `prospect.Designator`s, times are simulated seconds.

use prospect_introspect as introspect;
use prospect_introspect::{Binding, FailureStats};
use prospect_plan_core::{Failure, FailureClasses, NodeId, TaskNode, TaskPath, TaskTree};
use pyo3::IntoPyObjectExt;
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::designator::{PyDesignator, value_to_py};
use crate::errors::Error;
use crate::json::serialize;

/// The task tree of one run or rollout.
#[pyclass(module = "prospect", name = "TaskTree", frozen)]
#[derive(Clone)]
pub struct PyTaskTree {
    /// The tree.
    pub tree: TaskTree,
}

/// One task of a task tree.
#[pyclass(module = "prospect", name = "Task", frozen)]
#[derive(Clone)]
pub struct PyTask {
    tree: TaskTree,
    id: NodeId,
}

/// A plan failure: its class (by the paper's names, or a domain's own),
/// message, details and the path of the task that raised it.
#[pyclass(module = "prospect", name = "Failure", frozen)]
#[derive(Clone)]
pub struct PyFailure {
    /// The failure.
    pub failure: Failure,
    /// The tree it was found in: the domain classes of its failures are the
    /// names `is_a` knows besides the paper's.
    tree: TaskTree,
}

impl PyFailure {
    fn in_tree(failure: &Failure, tree: &TaskTree) -> PyFailure {
        PyFailure {
            failure: failure.clone(),
            tree: tree.clone(),
        }
    }
}

impl PyTaskTree {
    fn task(&self, id: NodeId) -> PyTask {
        PyTask {
            tree: self.tree.clone(),
            id,
        }
    }

    fn node_at(&self, path: &str) -> Result<&TaskNode, Error> {
        self.tree.find(&TaskPath::new(path)).ok_or_else(|| {
            Error::Py(PyKeyError::new_err(format!(
                "no task at path \"{path}\" (paths look like \"transporting/fetching/picking-up.2\"; \"\" is the root)"
            )))
        })
    }
}

impl PyTask {
    fn node(&self) -> &TaskNode {
        // A task handle is only made for ids of its own tree.
        &self.tree.nodes()[self.id.index()]
    }

    fn handle(&self, node: &TaskNode) -> PyTask {
        PyTask {
            tree: self.tree.clone(),
            id: node.id,
        }
    }
}

fn designator(d: Option<&prospect_designators::Designator>) -> Option<PyDesignator> {
    d.cloned().map(Into::into)
}

/// `ValueError` for a class name that is neither the paper's nor one of
/// `known`'s.
fn unknown_class(name: &str, known: &FailureClasses) -> Error {
    let names: Vec<&str> = known.iter().map(|c| c.name()).collect();
    Error::Value(format!(
        "unknown failure class \"{name}\" (classes: {})",
        names.join(", ")
    ))
}

/// A query binding as a Python value: tasks as `Task`, designators as
/// `Designator`, failures as `Failure`, atoms as `str`, numbers as `float`.
fn binding_to_py(py: Python<'_>, tree: &TaskTree, b: &Binding) -> PyResult<Py<PyAny>> {
    match b {
        Binding::Task { id, .. } => PyTask {
            tree: tree.clone(),
            id: *id,
        }
        .into_py_any(py),
        Binding::Atom(a) => a.into_py_any(py),
        Binding::Number(x) => x.into_py_any(py),
        Binding::Designator(d) => PyDesignator::from(d.clone()).into_py_any(py),
        Binding::Failure(f) => PyFailure::in_tree(f, tree).into_py_any(py),
        Binding::Value(v) => value_to_py(py, v),
    }
}

#[pymethods]
impl PyTaskTree {
    /// The number of tasks, the root included.
    fn __len__(&self) -> usize {
        self.tree.len()
    }

    /// The root task.
    #[getter]
    fn root(&self) -> PyTask {
        self.task(NodeId::ROOT)
    }

    /// Every task, in creation order (the root first).
    #[getter]
    fn nodes(&self) -> Vec<PyTask> {
        self.tree.nodes().iter().map(|n| self.task(n.id)).collect()
    }

    /// `task(SubtreePath, Task)`: every task below the task at `subtree`,
    /// depth first; with `None`, every task of the tree.
    #[pyo3(signature = (subtree=None))]
    fn tasks(&self, subtree: Option<&str>) -> Vec<PyTask> {
        let path = subtree.map(TaskPath::new);
        introspect::task(&self.tree, path.as_ref())
            .map(|n| self.task(n.id))
            .collect()
    }

    /// The task at `path` (`""` is the root); `KeyError` if there is none.
    fn find(&self, path: &str) -> Result<PyTask, Error> {
        Ok(self.task(self.node_at(path)?.id))
    }

    /// `action_subtask(SubtreePath, ActionType, Task, Action)`: every task
    /// below `subtree` that performed an action (of `action_type`, if
    /// given), with its action designator as grounded.
    #[pyo3(signature = (subtree="", action_type=None))]
    fn action_subtask(
        &self,
        subtree: &str,
        action_type: Option<&str>,
    ) -> Vec<(PyTask, PyDesignator)> {
        let path = TaskPath::new(subtree);
        introspect::action_subtask(&self.tree, &path, action_type)
            .map(|(n, d)| (self.task(n.id), d.clone().into()))
            .collect()
    }

    /// `action_task_previous_sibling(SubtreePath, Task, ActionType, Prev)`:
    /// the nearest earlier sibling of `task` that performed an action of
    /// `action_type`, or `None`.
    #[pyo3(signature = (task, action_type, subtree=""))]
    fn action_task_previous_sibling(
        &self,
        task: &PyTask,
        action_type: &str,
        subtree: &str,
    ) -> Option<PyTask> {
        let node = self.tree.get(task.id)?;
        introspect::action_task_previous_sibling(
            &self.tree,
            &TaskPath::new(subtree),
            node,
            action_type,
        )
        .map(|n| self.task(n.id))
    }

    /// `action_task_next_sibling(SubtreePath, Task, ActionType, Next)`.
    #[pyo3(signature = (task, action_type, subtree=""))]
    fn action_task_next_sibling(
        &self,
        task: &PyTask,
        action_type: &str,
        subtree: &str,
    ) -> Option<PyTask> {
        let node = self.tree.get(task.id)?;
        introspect::action_task_next_sibling(&self.tree, &TaskPath::new(subtree), node, action_type)
            .map(|n| self.task(n.id))
    }

    /// The last action task below `subtree`: "what was I last trying to do?".
    #[pyo3(signature = (subtree=""))]
    fn last_action(&self, subtree: &str) -> Option<PyTask> {
        introspect::last_action(&self.tree, &TaskPath::new(subtree)).map(|n| self.task(n.id))
    }

    /// The paper's `successful_fetch_and_deliver_params` below `parent`: one
    /// dict per successful fetch and deliver, with the grounded action
    /// designators `pick_navigating`, `picking_up`, `place_navigating`,
    /// `placing` and the paths `fetch_task`, `deliver_task`.
    #[pyo3(signature = (parent=""))]
    fn successful_fetch_and_deliver_params<'py>(
        &self,
        py: Python<'py>,
        parent: &str,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        prospect_fetch_deliver::params::successful_fetch_and_deliver_params(
            &self.tree,
            &TaskPath::new(parent),
        )
        .into_iter()
        .map(|p| {
            let d = PyDict::new(py);
            d.set_item("fetch_task", p.fetch_task.as_str())?;
            d.set_item("deliver_task", p.deliver_task.as_str())?;
            d.set_item("pick_navigating", PyDesignator::from(p.pick_navigating))?;
            d.set_item("picking_up", PyDesignator::from(p.picking_up))?;
            d.set_item("place_navigating", PyDesignator::from(p.place_navigating))?;
            d.set_item("placing", PyDesignator::from(p.placing))?;
            Ok(d)
        })
        .collect()
    }

    /// Failure statistics: `{"trees", "total", "by_class", "by_action",
    /// "by_object", "by_object_class"}`, each failure counted once where it
    /// was raised (below `subtree`, if given).
    #[pyo3(signature = (subtree=""))]
    fn failure_stats(&self, py: Python<'_>, subtree: &str) -> Result<Py<PyAny>, Error> {
        let mut s = FailureStats::default();
        s.add_subtree(&self.tree, &TaskPath::new(subtree));
        serialize(py, &s)
    }

    /// Evaluates a query of the introspection language, e.g.
    /// `"action_subtask(P, fetching, T, A), task_outcome(T, succeeded)"`:
    /// one dict per solution, variable name → value (a `Task`, a
    /// `Designator`, a `Failure`, a `str` atom or a `float`). Raises
    /// `ParseError` for a malformed query or an unknown predicate.
    fn query<'py>(&self, py: Python<'py>, text: &str) -> Result<Vec<Bound<'py, PyDict>>, Error> {
        let q = introspect::parse_query(text)?;
        let tree = self.tree.clone();
        let answers = py.detach(move || q.eval(&tree));
        let mut out = Vec::with_capacity(answers.rows.len());
        for row in &answers.rows {
            let d = PyDict::new(py);
            for (var, b) in answers.variables.iter().zip(row) {
                d.set_item(var, binding_to_py(py, &self.tree, b)?)?;
            }
            out.push(d);
        }
        Ok(out)
    }

    /// `{"nodes": [...]}`: the JSON form of the tree (the CLI's `task_tree`
    /// holds the same list of nodes).
    fn to_dict(&self, py: Python<'_>) -> Result<Py<PyAny>, Error> {
        serialize(py, &self.tree)
    }

    /// The tree as indented text, one task per line.
    fn to_text(&self) -> String {
        self.tree.to_text()
    }

    fn __str__(&self) -> String {
        self.tree.to_text()
    }

    fn __repr__(&self) -> String {
        format!(
            "TaskTree({} tasks, root {:?})",
            self.tree.len(),
            self.tree.root().map_or("", |r| r.name.as_str())
        )
    }
}

#[pymethods]
impl PyTask {
    /// The task's name: the action or motion type, or the sub-task's name.
    #[getter]
    fn name(&self) -> String {
        self.node().name.clone()
    }

    /// `task_path(Task, Path)`: its unique path, e.g.
    /// `"transporting/fetching/picking-up.2"` (`""` is the root).
    #[getter]
    fn path(&self) -> String {
        self.node().path.as_str().to_owned()
    }

    /// "action" or "motion" for performed designators, else `None`.
    #[getter]
    fn kind(&self) -> Option<&'static str> {
        self.node().kind.map(|k| k.as_str())
    }

    /// The plan that ran it.
    #[getter]
    fn plan(&self) -> String {
        self.node().plan.clone()
    }

    /// `task_outcome(Task, Outcome)`: "created", "running", "suspended",
    /// "succeeded", "evaporated" or "failed".
    #[getter]
    fn outcome(&self) -> String {
        format!("{}", introspect::task_outcome(self.node()))
    }

    /// `task_failure(Task, Failure)`: the failure a failed task ended with.
    #[getter]
    fn failure(&self) -> Option<PyFailure> {
        introspect::task_failure(self.node()).map(|f| PyFailure::in_tree(f, &self.tree))
    }

    /// The designator it ran with: as grounded, else as given.
    #[getter]
    fn designator(&self) -> Option<PyDesignator> {
        designator(self.node().designator())
    }

    /// The designator as given to `perform`.
    #[getter]
    fn given(&self) -> Option<PyDesignator> {
        designator(self.node().given.as_ref())
    }

    /// The designator as grounded by the reasoning rules.
    #[getter]
    fn grounded(&self) -> Option<PyDesignator> {
        designator(self.node().grounded.as_ref())
    }

    /// `task_created_at(Task, Time)`: simulated seconds.
    #[getter]
    fn created_at(&self) -> f64 {
        introspect::task_created_at(self.node()).sim.as_secs_f64()
    }

    /// `task_started_at(Task, Time)`: simulated seconds, `None` if it never started.
    #[getter]
    fn started_at(&self) -> Option<f64> {
        introspect::task_started_at(self.node()).map(|t| t.sim.as_secs_f64())
    }

    /// `task_ended_at(Task, Time)`: simulated seconds, `None` while running.
    #[getter]
    fn ended_at(&self) -> Option<f64> {
        introspect::task_ended_at(self.node()).map(|t| t.sim.as_secs_f64())
    }

    /// The parent task (`None` for the root).
    #[getter]
    fn parent(&self) -> Option<PyTask> {
        let p = self.node().parent?;
        self.tree.get(p).map(|n| self.handle(n))
    }

    /// The child tasks, in creation order.
    #[getter]
    fn children(&self) -> Vec<PyTask> {
        self.node()
            .children
            .iter()
            .filter_map(|c| self.tree.get(*c))
            .map(|n| self.handle(n))
            .collect()
    }

    /// Whether it performed an action designator.
    #[getter]
    fn is_action(&self) -> bool {
        self.node().is_action()
    }

    /// The tree it belongs to.
    #[getter]
    fn tree(&self) -> PyTaskTree {
        PyTaskTree {
            tree: self.tree.clone(),
        }
    }

    /// The JSON form of this node (as in the CLI's `task_tree`).
    fn to_dict(&self, py: Python<'_>) -> Result<Py<PyAny>, Error> {
        serialize(py, self.node())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyTask>().is_ok_and(|o| {
            let o = o.get();
            o.id == self.id && o.tree == self.tree
        })
    }

    fn __hash__(&self) -> u64 {
        u64::from(self.id.0)
    }

    fn __repr__(&self) -> String {
        let n = self.node();
        format!("Task({:?}, {})", n.path.as_str(), n.status)
    }
}

#[pymethods]
impl PyFailure {
    /// The failure class, by the paper's name (e.g.
    /// "manipulation-goal-in-collision").
    #[getter]
    fn failure_class(&self) -> &'static str {
        self.failure.class.name()
    }

    /// A human-readable sentence.
    #[getter]
    fn message(&self) -> String {
        self.failure.message.to_string()
    }

    /// The path of the task that raised it.
    #[getter]
    fn origin(&self) -> Option<String> {
        self.failure.origin.as_ref().map(|p| p.as_str().to_owned())
    }

    /// The pairs of bodies in collision, if that is the cause.
    #[getter]
    fn colliding_links(&self) -> Vec<(String, String)> {
        self.failure.details.colliding_links.clone()
    }

    /// The best IK residual, for unreachable poses.
    #[getter]
    fn ik_residual(&self) -> Option<f64> {
        self.failure.details.ik_residual
    }

    /// For a composite failure, the failures of the alternatives.
    #[getter]
    fn causes(&self) -> Vec<PyFailure> {
        self.failure
            .causes
            .iter()
            .map(|f| PyFailure::in_tree(f, &self.tree))
            .collect()
    }

    /// Whether its class is `failure_class` or below it in the hierarchy
    /// (e.g. `is_a("manipulation-failure")`), by the paper's names or those
    /// of the domain classes in its tree. `ValueError` for a name that is
    /// neither.
    fn is_a(&self, failure_class: &str) -> Result<bool, Error> {
        if self.failure.class.is_a_named(failure_class) {
            return Ok(true);
        }
        let known = FailureClasses::of_tree(&self.tree);
        match known.from_name(failure_class) {
            Some(_) => Ok(false),
            None => Err(unknown_class(failure_class, &known)),
        }
    }

    /// The JSON form (`class`, `message`, `details`, `origin`, `causes`).
    fn to_dict(&self, py: Python<'_>) -> Result<Py<PyAny>, Error> {
        serialize(py, &self.failure)
    }

    fn __str__(&self) -> String {
        self.failure.to_string()
    }

    fn __repr__(&self) -> String {
        format!("Failure({:?})", self.failure.to_string())
    }
}

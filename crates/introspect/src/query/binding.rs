//! The values variables are bound to.

use prospect_designators::{Designator, Value};
use prospect_plan_core::{Failure, NodeId, TaskPath};
use serde::Serialize;

/// The value of a variable in an answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", content = "value", rename_all = "kebab-case")]
pub enum Binding {
    /// A task, with its path.
    Task {
        /// The task's index.
        id: NodeId,
        /// The task's path.
        path: TaskPath,
    },
    /// A symbol: a path, a status, a failure class, an action type, ...
    Atom(String),
    /// A number (times are simulated seconds).
    Number(f64),
    /// A designator.
    Designator(Designator),
    /// A failure.
    Failure(Failure),
    /// Any other designator value.
    Value(Value),
}

impl Binding {
    /// The atom's text, if this is an atom.
    pub fn as_atom(&self) -> Option<&str> {
        match self {
            Binding::Atom(a) => Some(a),
            _ => None,
        }
    }

    /// Whether `self` and `other` denote the same thing: a task equals the
    /// atom of its path; numbers compare by value.
    pub fn matches(&self, other: &Binding) -> bool {
        match (self, other) {
            (Binding::Task { id: a, .. }, Binding::Task { id: b, .. }) => a == b,
            (Binding::Task { path, .. }, Binding::Atom(a))
            | (Binding::Atom(a), Binding::Task { path, .. }) => TaskPath::new(a) == *path,
            (Binding::Number(a), Binding::Number(b)) => a == b,
            _ => self == other,
        }
    }
}

impl std::fmt::Display for Binding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Binding::Task { path, .. } => write!(f, "task {path}"),
            Binding::Atom(a) => f.write_str(a),
            Binding::Number(x) => write!(f, "{x}"),
            Binding::Designator(d) => write!(f, "{d}"),
            Binding::Failure(e) => write!(f, "{e}"),
            Binding::Value(v) => write!(f, "{v}"),
        }
    }
}

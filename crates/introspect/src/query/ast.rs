//! The parsed form of a query.

use crate::query::Binding;
use prospect_designators::Position;

/// The predicates of the query language, as `(name, arity)`.
///
/// | predicate | meaning |
/// |---|---|
/// | `task(S, T)` | `T` is a task below subtree `S` (`_`: any task) |
/// | `task_path(T, P)` | `P` is the path of `T` |
/// | `task_name(T, N)` | `N` is the name (action type) of `T` |
/// | `task_outcome(T, O)` | `O` is the status of `T` |
/// | `task_failure(T, F)` | `T` failed with `F` |
/// | `failure_class(F, C)` | `F` is a `C` (is-a when `C` is given; its class when not) |
/// | `task_created_at(T, X)`, `task_started_at`, `task_ended_at` | simulated seconds |
/// | `action_subtask(S, Type, T, A)` | `T` below `S` performed action `A` of `Type` |
/// | `action_subtask(S, Type, T)` | the same without the designator |
/// | `action_task(S, Type, T, A)` | the same as `action_subtask/4` (the paper uses both) |
/// | `action_task_previous_sibling(S, T, Type, P)` | `P` is the nearest earlier sibling action of `Type` |
/// | `action_task_next_sibling(S, T, Type, N)` | `N` is the nearest later sibling action of `Type` |
/// | `desig_value(D, Key, V)` | designator `D` has `V` under `Key` |
///
/// A subtree argument may be a path atom (`'transporting/fetching'`), a
/// task, or an unbound variable, which stands for the whole tree and is
/// bound to the root path `/`.
pub const PREDICATES: &[(&str, usize)] = &[
    ("task", 2),
    ("task_path", 2),
    ("task_name", 2),
    ("task_outcome", 2),
    ("task_failure", 2),
    ("failure_class", 2),
    ("task_created_at", 2),
    ("task_started_at", 2),
    ("task_ended_at", 2),
    ("action_subtask", 4),
    ("action_subtask", 3),
    ("action_task", 4),
    ("action_task_previous_sibling", 4),
    ("action_task_next_sibling", 4),
    ("desig_value", 3),
];

/// One argument of a goal.
#[derive(Debug, Clone, PartialEq)]
pub enum Arg {
    /// A variable, by index into [`Query::variables`]. `_` gets a fresh
    /// index each time it occurs.
    Var(usize),
    /// A constant.
    Const(Binding),
}

/// One predicate call.
#[derive(Debug, Clone, PartialEq)]
pub struct Goal {
    /// The predicate's name.
    pub name: String,
    /// Its arguments.
    pub args: Vec<Arg>,
    /// Where the call starts in the query text.
    pub position: Position,
}

/// A parsed query: goals to prove left to right.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// The goals.
    pub goals: Vec<Goal>,
    /// The variable names by index (`_` for anonymous ones).
    pub variables: Vec<String>,
}

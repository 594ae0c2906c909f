//! Evaluation of queries against a task tree: goals left to right, each
//! extending the bindings found so far (a join, as Prolog's backtracking
//! enumerates them).

use prospect_designators::Value;
use prospect_plan_core::{TaskNode, TaskPath, TaskTree, Timestamp};
use serde::Serialize;

use crate::IntrospectError;
use crate::predicates::{self, action_of};
use crate::query::{Arg, Binding, Goal, Query, parse_query};

/// The answers of a query: one row per solution, one column per named
/// variable (anonymous `_` variables are left out), in order of first
/// appearance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Answers {
    /// The named variables.
    pub variables: Vec<String>,
    /// The solutions.
    pub rows: Vec<Vec<Binding>>,
}

impl Answers {
    /// The value of `variable` in every row.
    pub fn column(&self, variable: &str) -> Vec<&Binding> {
        match self.variables.iter().position(|v| v == variable) {
            Some(i) => self.rows.iter().filter_map(|r| r.get(i)).collect(),
            None => Vec::new(),
        }
    }

    /// Whether there is no solution.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}

/// Parses and evaluates `text` over `tree`.
///
/// ```
/// # use prospect_designators::{Designator, Kind};
/// # use prospect_plan_core::{NodeId, TaskTreeBuilder, Timestamp};
/// # let t = Timestamp::default();
/// # let mut b = TaskTreeBuilder::new("top-level", t, None);
/// # let f = b.create(NodeId::ROOT, "fetching", Some(Kind::Action), "fetching", Some(Designator::action("fetching")), t);
/// # b.start(f, t); b.succeed(f, None, t);
/// # let tree = b.finish();
/// let answers = prospect_introspect::query(
///     &tree,
///     "action_subtask(P, fetching, T, A), task_outcome(T, succeeded)",
/// )
/// .unwrap();
/// assert_eq!(answers.variables, ["P", "T", "A"]);
/// assert_eq!(answers.rows.len(), 1);
/// assert_eq!(answers.column("T")[0].to_string(), "task fetching");
/// ```
pub fn query(tree: &TaskTree, text: &str) -> Result<Answers, IntrospectError> {
    Ok(parse_query(text)?.eval(tree))
}

type Env = Vec<Option<Binding>>;

impl Query {
    /// Evaluates the query over `tree`.
    pub fn eval(&self, tree: &TaskTree) -> Answers {
        let mut envs: Vec<Env> = vec![vec![None; self.variables.len()]];
        for goal in &self.goals {
            let mut next = Vec::new();
            for env in &envs {
                let inputs: Vec<Option<&Binding>> = goal
                    .args
                    .iter()
                    .map(|a| match a {
                        Arg::Var(i) => env.get(*i).and_then(Option::as_ref),
                        Arg::Const(b) => Some(b),
                    })
                    .collect();
                for tuple in solve(tree, goal, &inputs) {
                    if let Some(e) = unify(env, &goal.args, tuple) {
                        next.push(e);
                    }
                }
            }
            envs = next;
            if envs.is_empty() {
                break;
            }
        }
        let named: Vec<usize> = (0..self.variables.len())
            .filter(|i| self.variables[*i] != "_")
            .collect();
        Answers {
            variables: named.iter().map(|i| self.variables[*i].clone()).collect(),
            rows: envs
                .into_iter()
                .map(|e| {
                    named
                        .iter()
                        .map(|i| e[*i].clone().unwrap_or(Binding::Atom("_".into())))
                        .collect()
                })
                .collect(),
        }
    }
}

fn unify(env: &Env, args: &[Arg], tuple: Vec<Binding>) -> Option<Env> {
    // Check first, so that rejected tuples cost no copy of the bindings.
    let consistent = args.iter().zip(&tuple).all(|(arg, value)| match arg {
        Arg::Const(c) => c.matches(value),
        Arg::Var(i) => env[*i].as_ref().is_none_or(|b| b.matches(value)),
    });
    if !consistent {
        return None;
    }
    let mut e = env.clone();
    for (arg, value) in args.iter().zip(tuple) {
        if let Arg::Var(i) = arg
            && e[*i].is_none()
        {
            e[*i] = Some(value);
        }
    }
    Some(e)
}

fn tb(n: &TaskNode) -> Binding {
    Binding::Task {
        id: n.id,
        path: n.path.clone(),
    }
}

fn task_of<'t>(tree: &'t TaskTree, b: &Binding) -> Option<&'t TaskNode> {
    match b {
        Binding::Task { id, .. } => tree.get(*id),
        Binding::Atom(a) => tree.find(&TaskPath::new(a)),
        _ => None,
    }
}

/// The subtree an argument names, and what to bind it to.
fn subtree_of(b: Option<&Binding>) -> Option<(TaskPath, Binding)> {
    match b {
        None => Some((TaskPath::root(), Binding::Atom("/".into()))),
        Some(Binding::Task { path, .. }) => Some((path.clone(), b?.clone())),
        Some(Binding::Atom(a)) => Some((TaskPath::new(a), b?.clone())),
        Some(_) => None,
    }
}

/// The tasks an argument ranges over: the one it names, or all.
fn tasks<'t>(tree: &'t TaskTree, b: Option<&Binding>) -> Vec<&'t TaskNode> {
    match b {
        Some(b) => task_of(tree, b).into_iter().collect(),
        None => tree.nodes().iter().collect(),
    }
}

fn secs(t: Timestamp) -> Binding {
    Binding::Number(t.sim.as_secs_f64())
}

fn value_binding(v: &Value) -> Binding {
    match v {
        Value::Symbol(s) => Binding::Atom(s.as_str().to_owned()),
        Value::Designator(d) => Binding::Designator(d.clone()),
        v => match v.as_number() {
            Some(x) => Binding::Number(x),
            None => Binding::Value(v.clone()),
        },
    }
}

fn solve(tree: &TaskTree, goal: &Goal, a: &[Option<&Binding>]) -> Vec<Vec<Binding>> {
    let arg = |i: usize| a.get(i).copied().flatten();
    let atom = |i: usize| arg(i).and_then(Binding::as_atom);
    match (goal.name.as_str(), a.len()) {
        ("task", 2) => {
            if arg(0).is_none() {
                return tasks(tree, arg(1))
                    .into_iter()
                    .map(|n| vec![Binding::Atom("/".into()), tb(n)])
                    .collect();
            }
            let Some((sub, sb)) = subtree_of(arg(0)) else {
                return Vec::new();
            };
            predicates::task(tree, Some(&sub))
                .filter(|n| arg(1).is_none_or(|t| t.matches(&tb(n))))
                .map(|n| vec![sb.clone(), tb(n)])
                .collect()
        }
        ("task_path", 2) => {
            let candidates = match (arg(0), atom(1)) {
                (None, Some(p)) => tree.find(&TaskPath::new(p)).into_iter().collect(),
                (t, _) => tasks(tree, t),
            };
            candidates
                .into_iter()
                .map(|n| vec![tb(n), Binding::Atom(n.path.to_string())])
                .collect()
        }
        ("task_name", 2) => tasks(tree, arg(0))
            .into_iter()
            .map(|n| vec![tb(n), Binding::Atom(n.name.clone())])
            .collect(),
        ("task_outcome", 2) => tasks(tree, arg(0))
            .into_iter()
            .map(|n| vec![tb(n), Binding::Atom(n.status.as_str().to_owned())])
            .collect(),
        ("task_failure", 2) => tasks(tree, arg(0))
            .into_iter()
            .filter_map(|n| {
                predicates::task_failure(n).map(|f| vec![tb(n), Binding::Failure(f.clone())])
            })
            .collect(),
        ("failure_class", 2) => {
            let Some(Binding::Failure(f)) = arg(0) else {
                return Vec::new();
            };
            match atom(1) {
                // By name through the failure's own ancestors, so a
                // domain's classes match with no list of them: a failure
                // is a `C` exactly when `C` names its class or an ancestor.
                Some(c) if f.class.is_a_named(c) => vec![vec![
                    Binding::Failure(f.clone()),
                    Binding::Atom(c.to_owned()),
                ]],
                Some(_) => Vec::new(),
                None => vec![vec![
                    Binding::Failure(f.clone()),
                    Binding::Atom(f.class.name().to_owned()),
                ]],
            }
        }
        ("task_created_at", 2) => tasks(tree, arg(0))
            .into_iter()
            .map(|n| vec![tb(n), secs(predicates::task_created_at(n))])
            .collect(),
        ("task_started_at", 2) => tasks(tree, arg(0))
            .into_iter()
            .filter_map(|n| predicates::task_started_at(n).map(|t| vec![tb(n), secs(t)]))
            .collect(),
        ("task_ended_at", 2) => tasks(tree, arg(0))
            .into_iter()
            .filter_map(|n| predicates::task_ended_at(n).map(|t| vec![tb(n), secs(t)]))
            .collect(),
        ("action_subtask" | "action_task", 3 | 4) => {
            let Some((sub, sb)) = subtree_of(arg(0)) else {
                return Vec::new();
            };
            let ty = atom(1);
            let row = |n: &TaskNode, d: &prospect_designators::Designator| {
                let mut r = vec![sb.clone(), Binding::Atom(n.name.clone()), tb(n)];
                if a.len() == 4 {
                    r.push(Binding::Designator(d.clone()));
                }
                r
            };
            match arg(2).and_then(|t| task_of(tree, t)) {
                Some(n) => match action_of(n, ty) {
                    Some(d) if n.path.is_within(&sub) && n.path != sub => vec![row(n, d)],
                    _ => Vec::new(),
                },
                None if arg(2).is_some() => Vec::new(),
                None => predicates::action_subtask(tree, &sub, ty)
                    .map(|(n, d)| row(n, d))
                    .collect(),
            }
        }
        (name @ ("action_task_previous_sibling" | "action_task_next_sibling"), 4) => {
            let Some((sub, sb)) = subtree_of(arg(0)) else {
                return Vec::new();
            };
            let previous = name == "action_task_previous_sibling";
            let starts: Vec<&TaskNode> = match arg(1) {
                Some(t) => task_of(tree, t).into_iter().collect(),
                None => predicates::action_subtask(tree, &sub, None)
                    .map(|(n, _)| n)
                    .collect(),
            };
            let ty = atom(2);
            starts
                .into_iter()
                .filter(|n| n.path.is_within(&sub))
                .filter_map(|n| {
                    let mut sibs: Box<dyn Iterator<Item = &TaskNode>> = if previous {
                        Box::new(tree.previous_siblings(n.id))
                    } else {
                        Box::new(tree.next_siblings(n.id))
                    };
                    let s = sibs.find(|s| action_of(s, ty).is_some())?;
                    Some(vec![
                        sb.clone(),
                        tb(n),
                        Binding::Atom(s.name.clone()),
                        tb(s),
                    ])
                })
                .collect()
        }
        ("desig_value", 3) => {
            let Some(Binding::Designator(d)) = arg(0) else {
                return Vec::new();
            };
            d.props()
                .iter()
                .filter(|(k, _)| atom(1).is_none_or(|key| k.as_str() == key))
                .map(|(k, v)| {
                    vec![
                        Binding::Designator(d.clone()),
                        Binding::Atom(k.as_str().to_owned()),
                        value_binding(v),
                    ]
                })
                .collect()
        }
        _ => Vec::new(),
    }
}

//! Fixtures shared by the scenarios: scene paths, domains, task-tree look-ups
//! and JSON without wall times.

use std::path::PathBuf;
use std::sync::Arc;

use prospect_designators::{Designator, Pose};
use prospect_fetch_deliver::{Domain, Scene};
use prospect_introspect::{Binding, query};
use prospect_plan_core::{TaskNode, TaskTree};

/// A scene of this package (`tests/scenes/<name>.toml`).
pub fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(format!("{name}.toml"))
}

/// The built-in breakfast scene.
pub fn breakfast_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/breakfast.toml")
}

/// Loads a scene of this package.
pub fn scene(name: &str) -> Scene {
    let path = scene_path(name);
    Scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The breakfast scene.
pub fn breakfast() -> Scene {
    Scene::load(&breakfast_path()).unwrap()
}

/// The domain of a scene of this package, with the default retries.
pub fn domain(name: &str) -> Arc<Domain> {
    Domain::new(scene(name)).unwrap()
}

/// The tasks a query binds `variable` to, in row order.
pub fn tasks<'t>(tree: &'t TaskTree, text: &str, variable: &str) -> Vec<&'t TaskNode> {
    let answers = query(tree, text).unwrap_or_else(|e| panic!("query {text}: {e}"));
    answers
        .column(variable)
        .into_iter()
        .map(|b| task_of(tree, b))
        .collect()
}

/// The task a binding names.
pub fn task_of<'t>(tree: &'t TaskTree, b: &Binding) -> &'t TaskNode {
    match b {
        Binding::Task { id, .. } => tree.get(*id).unwrap(),
        other => panic!("not a task: {other}"),
    }
}

/// The pose of the object designator of `d` (`(object (an object ... (pose P)))`).
pub fn object_pose(d: &Designator) -> Option<Pose> {
    d.get_designator("object")
        .and_then(|o| o.get_pose("pose"))
        .copied()
}

/// Horizontal distance between two poses (metres).
pub fn xy_distance(a: &Pose, b: &Pose) -> f64 {
    (a.position[0] - b.position[0]).hypot(a.position[1] - b.position[1])
}

/// `value` with every wall-clock figure removed (keys containing `wall`):
/// they legitimately differ between runs; everything else must not.
pub fn without_wall_times(mut value: serde_json::Value) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(map) => {
                map.retain(|k, _| !k.contains("wall"));
                map.values_mut().for_each(strip);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut value);
    value
}

/// The answers of a query as rows of `(variable, binding)`.
pub fn rows(tree: &TaskTree, text: &str) -> Vec<Vec<(String, Binding)>> {
    let answers = query(tree, text).unwrap_or_else(|e| panic!("query {text}: {e}"));
    answers
        .rows
        .iter()
        .map(|r| {
            answers
                .variables
                .iter()
                .cloned()
                .zip(r.iter().cloned())
                .collect()
        })
        .collect()
}

/// The binding of `variable` in a row of [`rows`].
pub fn get<'r>(row: &'r [(String, Binding)], variable: &str) -> &'r Binding {
    row.iter()
        .find(|(v, _)| v == variable)
        .map(|(_, b)| b)
        .unwrap_or_else(|| panic!("no variable {variable}"))
}

/// The failure a binding holds.
pub fn failure_of(b: &Binding) -> &prospect_plan_core::Failure {
    match b {
        Binding::Failure(f) => f,
        other => panic!("not a failure: {other}"),
    }
}

/// The designator a binding holds.
pub fn designator_of(b: &Binding) -> &Designator {
    match b {
        Binding::Designator(d) => d,
        other => panic!("not a designator: {other}"),
    }
}

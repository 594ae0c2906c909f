//! The textual query language over the transport tree.

use prospect_introspect::{Binding, query};

use crate::transport::transport_tree;

fn rows(text: &str) -> Vec<String> {
    let tree = transport_tree();
    let a = query(&tree, text).unwrap();
    a.rows
        .iter()
        .map(|r| {
            a.variables
                .iter()
                .zip(r)
                .map(|(v, b)| format!("{v}={b}"))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect()
}

#[test]
fn the_issue_example() {
    assert_eq!(
        rows("action_subtask(P, fetching, T, A), task_outcome(T, succeeded)"),
        [
            "P=/ T=task transporting/fetching A=(an action (type fetching) (object (an object (type milk))) (robot-location (a location (for picking))))"
        ]
    );
}

#[test]
fn failed_pick_ups_and_their_failure_classes() {
    assert_eq!(
        rows(
            "action_subtask('transporting/fetching', picking-up, T, _), task_outcome(T, failed), \
             task_failure(T, F), failure_class(F, manipulation-failure), failure_class(F, C)."
        ),
        [
            "T=task transporting/fetching/picking-up F=manipulation-pose-unreachable: no IK solution [ik residual 4.000e-2] C=manipulation-pose-unreachable"
        ]
    );
}

#[test]
fn parameters_of_the_successful_pick_up() {
    assert_eq!(
        rows(
            "action_subtask(transporting, picking-up, T, A), task_outcome(T, succeeded), \
             desig_value(A, arm, Arm), desig_value(A, grasp, G), \
             action_task_previous_sibling(_, T, navigating, N), action_task(_, navigating, N, NA), \
             desig_value(NA, location, L), desig_value(L, x, X)"
        ),
        [
            "T=task transporting/fetching/picking-up#2 A=(an action (type picking-up) (object (an object (type milk))) (arm right) (grasp front)) Arm=right G=front N=task transporting/fetching/navigating#2 NA=(an action (type navigating) (location (a location (for picking) (x 2.0)))) L=(a location (for picking) (x 2.0)) X=2"
        ]
    );
}

#[test]
fn times_paths_and_constants() {
    assert_eq!(
        rows(
            "task_path(T, 'transporting/fetching/navigating#2'), task_started_at(T, S), task_ended_at(T, E)"
        ),
        ["T=task transporting/fetching/navigating#2 S=2 E=4"]
    );
    assert_eq!(
        rows("task(transporting/delivering, T), task_name(T, placing)").len(),
        1
    );
    assert_eq!(rows("task_outcome(transporting, failed)").len(), 0);
    assert_eq!(rows("task_outcome(transporting, succeeded)"), [""]);
    let tree = transport_tree();
    let a = query(&tree, "task_failure(T, F)").unwrap();
    assert_eq!(
        a.rows.len(),
        4,
        "two raised, two propagated to their actions"
    );
    assert!(matches!(a.rows[0][0], Binding::Task { .. }));
    let json = serde_json::to_string(&a).unwrap();
    assert!(json.contains("\"type\":\"task\""));
}

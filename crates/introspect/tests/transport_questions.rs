//! The paper's questions, answered with the typed predicates over a
//! transport task tree.

use prospect_introspect::{
    action_subtask, action_task_next_sibling, action_task_previous_sibling, last_action, task,
    task_failure, task_outcome,
};
use prospect_plan_core::{FailureClass, Status, TaskPath};

use crate::transport::transport_tree;

fn paths(tree: &prospect_plan_core::TaskTree) -> Vec<String> {
    task(tree, None)
        .map(|n| format!("{} {}", n.path, n.status))
        .collect()
}

#[test]
fn the_tree_has_the_expected_shape() {
    let tree = transport_tree();
    assert_eq!(
        paths(&tree),
        [
            "/ succeeded",
            "transporting succeeded",
            "transporting/fetching succeeded",
            "transporting/fetching/navigating failed",
            "transporting/fetching/navigating/moving-base failed",
            "transporting/fetching/navigating#2 succeeded",
            "transporting/fetching/navigating#2/moving-base succeeded",
            "transporting/fetching/picking-up failed",
            "transporting/fetching/picking-up/moving-arm failed",
            "transporting/fetching/picking-up#2 succeeded",
            "transporting/fetching/picking-up#2/moving-arm succeeded",
            "transporting/fetching/picking-up#2/moving-arm#2 succeeded",
            "transporting/delivering succeeded",
            "transporting/delivering/navigating succeeded",
            "transporting/delivering/navigating/moving-base succeeded",
            "transporting/delivering/placing succeeded",
            "transporting/delivering/placing/moving-arm succeeded",
        ],
        "{tree}"
    );
}

#[test]
fn what_was_the_last_action_i_was_trying_to_perform() {
    let tree = transport_tree();
    let last = last_action(&tree, &TaskPath::root()).unwrap();
    assert_eq!(last.path.as_str(), "transporting/delivering/placing");
    let in_fetch = last_action(&tree, &"transporting/fetching".into()).unwrap();
    assert_eq!(in_fetch.path.as_str(), "transporting/fetching/picking-up#2");
}

#[test]
fn which_parameters_did_i_use_and_did_it_succeed() {
    let tree = transport_tree();
    // The succeeded picking-up below the fetching task, and the navigating
    // action just before it: the grounded arm, grasp and base location.
    let fetch = tree.find(&"transporting/fetching".into()).unwrap();
    assert_eq!(task_outcome(fetch), Status::Succeeded);
    let (pick, action) = action_subtask(&tree, &fetch.path, Some("picking-up"))
        .find(|(n, _)| task_outcome(n) == Status::Succeeded)
        .unwrap();
    assert_eq!(pick.path.as_str(), "transporting/fetching/picking-up#2");
    assert_eq!(
        action.get_symbol("arm"),
        Some("right"),
        "the grounded, successful arm"
    );
    assert_eq!(action.get_symbol("grasp"), Some("front"));
    assert!(action.is_grounded());
    let nav = action_task_previous_sibling(&tree, &fetch.path, pick, "navigating").unwrap();
    assert_eq!(
        nav.designator()
            .and_then(|d| d.get_designator("location"))
            .and_then(|l| l.get_number("x")),
        Some(2.0),
        "the base location that worked"
    );
    // Below delivering there is no picking-up at all.
    assert_eq!(
        action_subtask(&tree, &"transporting/delivering".into(), Some("picking-up")).count(),
        0
    );
}

#[test]
fn what_were_the_failures() {
    let tree = transport_tree();
    let fetch_path: TaskPath = "transporting/fetching".into();
    let failed: Vec<_> = action_subtask(&tree, &fetch_path, None)
        .filter_map(|(n, _)| task_failure(n).map(|f| (n.path.to_string(), f.class)))
        .collect();
    assert_eq!(
        failed,
        [
            (
                "transporting/fetching/navigating".to_owned(),
                FailureClass::NavigationGoalInCollision
            ),
            (
                "transporting/fetching/picking-up".to_owned(),
                FailureClass::ManipulationPoseUnreachable
            ),
        ]
    );
    let nav = tree
        .find(&"transporting/fetching/navigating".into())
        .unwrap();
    let f = task_failure(nav).unwrap();
    assert_eq!(
        f.details.colliding_links,
        [("base_link".into(), "sink_area".into())]
    );
    assert_eq!(
        f.origin.as_ref().unwrap().as_str(),
        "transporting/fetching/navigating/moving-base"
    );
}

#[test]
fn siblings_link_pick_ups_to_their_navigation() {
    let tree = transport_tree();
    let fetch: TaskPath = "transporting/fetching".into();
    let pick2 = tree
        .find(&"transporting/fetching/picking-up#2".into())
        .unwrap();
    let prev = action_task_previous_sibling(&tree, &fetch, pick2, "navigating").unwrap();
    assert_eq!(prev.path.as_str(), "transporting/fetching/navigating#2");
    let nav1 = tree
        .find(&"transporting/fetching/navigating".into())
        .unwrap();
    let next = action_task_next_sibling(&tree, &fetch, nav1, "picking-up").unwrap();
    assert_eq!(next.path.as_str(), "transporting/fetching/picking-up");
    assert!(
        action_task_previous_sibling(
            &tree,
            &"transporting/delivering".into(),
            pick2,
            "navigating"
        )
        .is_none()
    );
}

//! The domain's own failure classes: they join the paper's hierarchy, the
//! plans' handlers catch them through their paper parents, and they show
//! in the task tree, the failure statistics and the query language, and
//! read back by name with the domain's classes.

use prospect_example_drawer::failures::{CLASSES, HANDLE_UNREACHABLE, PULL_BLOCKED};
use prospect_example_drawer::program;
use prospect_introspect::{Binding, FailureStats, query};
use prospect_plan_core::{Failure, FailureClass, FailureClasses, Status, TaskTree};

use crate::opening_the_drawer::open;

#[test]
fn the_domain_s_classes_join_the_hierarchy() {
    let classes = FailureClasses::new(CLASSES).unwrap();
    assert_eq!(program().failure_classes(), &classes);
    assert_eq!(classes.domain(), CLASSES);
    assert!(HANDLE_UNREACHABLE.is_a(FailureClass::ManipulationPoseUnreachable));
    assert!(PULL_BLOCKED.is_a(FailureClass::ManipulationLowLevel));
    for c in CLASSES {
        assert!(c.is_a(FailureClass::Manipulation), "{c}");
        assert!(c.is_a(FailureClass::LowLevel), "{c}");
        assert!(!c.is_a(FailureClass::Navigation), "{c}");
        assert!(c.is_recoverable());
        assert_eq!(classes.from_name(c.name()), Some(c));
        assert_eq!(FailureClasses::default().from_name(c.name()), None);
    }
    assert!(!PULL_BLOCKED.is_a(FailureClass::ManipulationPoseUnreachable));
    assert!(!HANDLE_UNREACHABLE.is_a(PULL_BLOCKED));
}

/// The first rollout tree with a blocked pull, and the task that raised it.
fn blocked_pull(trees: &[&TaskTree]) -> (TaskTree, usize) {
    for tree in trees {
        if let Some(n) = tree
            .nodes()
            .iter()
            .find(|n| n.raised_failure().is_some_and(|f| f.class == PULL_BLOCKED))
        {
            return ((*tree).clone(), n.id.index());
        }
    }
    panic!("no rollout had its pull blocked");
}

#[test]
fn a_blocked_pull_is_in_the_tree_the_statistics_and_the_queries_and_is_handled() {
    // Seed 4's rollouts fail with both domain classes (see
    // `opening_the_drawer`), and recover.
    let report = open(4);
    let record = &report.state.projections[0];
    let trees: Vec<&TaskTree> = record
        .rollouts
        .iter()
        .filter_map(|r| r.tree.as_ref())
        .collect();
    let (tree, at) = blocked_pull(&trees);
    let node = &tree.nodes()[at];

    // The task tree: raised by a motion of the pull, under `pulling`.
    assert_eq!(node.name, "moving-tool");
    assert!(node.path.as_str().contains("pulling"), "{}", node.path);
    assert_eq!(node.status, Status::Failed);
    let f = node.raised_failure().unwrap();
    assert!(f.is_a(FailureClass::ManipulationLowLevel) && f.is_a(FailureClass::Manipulation));
    assert!(
        tree.to_text().contains("drawer-pull-blocked"),
        "{}",
        tree.to_text()
    );
    // The handler catching manipulation failures caught it: the plan went
    // on (parking, the other arm or the next base pose) after the pull.
    assert!(
        tree.nodes()[at + 1..]
            .iter()
            .any(|n| n.name == "parking" || n.name == "navigating"),
        "{}",
        tree.to_text()
    );

    // The statistics, by class and by is-a of its paper parent.
    let stats = FailureStats::from_trees([&tree]);
    let blocked = stats.by_class[&PULL_BLOCKED];
    assert!(blocked >= 1, "{stats:?}");
    assert!(stats.count_is_a(FailureClass::ManipulationLowLevel) >= blocked);
    assert_eq!(stats.by_action["pulling"], blocked, "{stats:?}");
    let json = serde_json::to_value(&stats).unwrap();
    assert_eq!(json["by_class"]["drawer-pull-blocked"], blocked);

    // The query language, by its name and by its parent's.
    let tasks = |class: &str| -> Vec<String> {
        query(
            &tree,
            &format!("task_failure(T, F), failure_class(F, {class})"),
        )
        .unwrap()
        .column("T")
        .iter()
        .filter_map(|b| match b {
            Binding::Task { path, .. } => Some(path.to_string()),
            _ => None,
        })
        .collect()
    };
    let by_name = tasks("drawer-pull-blocked");
    assert!(by_name.contains(&node.path.to_string()), "{by_name:?}");
    let by_parent = tasks("manipulation-low-level-failure");
    assert!(
        by_name.iter().all(|p| by_parent.contains(p)),
        "{by_parent:?}"
    );
    assert!(
        tasks("navigation-failure")
            .iter()
            .all(|p| !by_name.contains(p))
    );

    // Its name reads back with the domain's classes only.
    let written = serde_json::to_value(f).unwrap();
    assert_eq!(written["class"], "drawer-pull-blocked");
    let back = Failure::deserialize_with(&written, program().failure_classes()).unwrap();
    assert_eq!(&back, f);
    assert!(serde_json::from_value::<Failure>(written).is_err());
}

#[test]
fn an_out_of_reach_handle_is_a_manipulation_pose_unreachable() {
    let report = open(4);
    let record = &report.state.projections[0];
    let mut stats = FailureStats::default();
    for r in &record.rollouts {
        stats.merge(&r.failures);
    }
    let n = stats.by_class[&HANDLE_UNREACHABLE];
    assert!(n > 0, "{stats:?}");
    assert_eq!(
        stats
            .by_class
            .get(&FailureClass::ManipulationPoseUnreachable),
        None
    );
    assert_eq!(
        stats.count_is_a(FailureClass::ManipulationPoseUnreachable),
        n
    );
    assert!(stats.by_action["grasping"] >= n, "{stats:?}");
}

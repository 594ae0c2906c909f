//! A domain's own failure classes in the statistics and the query
//! language: counted by class, by is-a of the paper's parents, and matched
//! by name (their own or an ancestor's).

use prospect_designators::{Designator, Kind};
use prospect_introspect::{FailureStats, query};
use prospect_plan_core::{
    DomainClass, Failure, FailureClass as F, NodeId, TaskTree, TaskTreeBuilder, Timestamp,
};

const PULL_BLOCKED: F = F::Domain(&DomainClass::new(
    "drawer-pull-blocked",
    &[F::ManipulationLowLevel],
));
const HANDLE_LOOSE: F = F::Domain(&DomainClass::new(
    "drawer-handle-loose",
    &[PULL_BLOCKED, F::GripperLowLevel],
));

/// `opening` of a drawer: two pulls that fail with domain classes, one
/// navigation that fails with the paper's, a last pull that works.
fn opening_tree() -> TaskTree {
    let t = Timestamp::default();
    let mut b = TaskTreeBuilder::new("top-level", t, None);
    let opening = b.create(
        NodeId::ROOT,
        "opening",
        Some(Kind::Action),
        "opening",
        Some(Designator::action("opening").with("object", Designator::object("drawer"))),
        t,
    );
    b.start(opening, t);
    for class in [
        Some(PULL_BLOCKED),
        Some(F::NavigationGoalInCollision),
        Some(HANDLE_LOOSE),
        None,
    ] {
        let name = if class == Some(F::NavigationGoalInCollision) {
            "navigating"
        } else {
            "pulling"
        };
        let task = b.create(
            opening,
            name,
            Some(Kind::Action),
            name,
            Some(Designator::action(name)),
            t,
        );
        b.start(task, t);
        match class {
            Some(c) => {
                b.fail(task, Failure::new(c, "scripted"), t);
            }
            None => b.succeed(task, None, t),
        }
    }
    b.succeed(opening, None, t);
    b.succeed(NodeId::ROOT, None, t);
    b.finish()
}

#[test]
fn statistics_count_domain_classes_and_their_paper_parents() {
    let tree = opening_tree();
    let s = FailureStats::from_trees([&tree]);
    assert_eq!(s.total, 3);
    assert_eq!(s.by_class[&PULL_BLOCKED], 1);
    assert_eq!(s.by_class[&HANDLE_LOOSE], 1);
    assert_eq!(s.by_action["pulling"], 2);
    assert_eq!(s.count_is_a(PULL_BLOCKED), 2);
    assert_eq!(s.count_is_a(F::Manipulation), 2);
    assert_eq!(s.count_is_a(F::GripperLowLevel), 1);
    assert_eq!(s.count_is_a(F::LowLevel), 3);
    assert_eq!(s.count_object_is_a("drawer", F::ManipulationLowLevel), 2);
    // The paper's classes come first, then the domain's.
    let classes: Vec<F> = s.by_class.keys().copied().collect();
    assert_eq!(
        classes,
        [F::NavigationGoalInCollision, HANDLE_LOOSE, PULL_BLOCKED]
    );
    let json = serde_json::to_value(&s).unwrap();
    assert_eq!(json["by_class"]["drawer-pull-blocked"], 1);
    assert_eq!(json["by_object_class"]["drawer"]["drawer-handle-loose"], 1);
}

#[test]
fn queries_match_domain_classes_by_their_names_and_their_ancestors() {
    let tree = opening_tree();
    let failed = |class: &str| -> Vec<String> {
        query(
            &tree,
            &format!("task_failure(T, F), failure_class(F, {class}), failure_class(F, C)"),
        )
        .unwrap()
        .column("C")
        .iter()
        .map(|b| b.to_string())
        .collect()
    };
    assert_eq!(
        failed("drawer-pull-blocked"),
        ["drawer-pull-blocked", "drawer-handle-loose"]
    );
    assert_eq!(failed("drawer-handle-loose"), ["drawer-handle-loose"]);
    assert_eq!(
        failed("manipulation-failure"),
        ["drawer-pull-blocked", "drawer-handle-loose"]
    );
    assert_eq!(failed("gripper-low-level-failure"), ["drawer-handle-loose"]);
    assert_eq!(
        failed("low-level-failure"),
        [
            "drawer-pull-blocked",
            "navigation-goal-in-collision",
            "drawer-handle-loose"
        ]
    );
    assert!(failed("drawer-stuck").is_empty());
    assert!(
        failed("navigation-failure")
            .iter()
            .all(|c| c == "navigation-goal-in-collision")
    );
}

//! Failure statistics over trees, for the experiment tables.

use prospect_introspect::FailureStats;
use prospect_plan_core::FailureClass;

use crate::transport::transport_tree;

#[test]
fn counts_each_failure_once_where_it_was_raised() {
    let tree = transport_tree();
    let s = FailureStats::from_trees([&tree, &tree]);
    assert_eq!(s.trees, 2);
    assert_eq!(s.total, 4);
    assert_eq!(s.by_class[&FailureClass::NavigationGoalInCollision], 2);
    assert_eq!(s.by_class[&FailureClass::ManipulationPoseUnreachable], 2);
    assert_eq!(s.by_action["navigating"], 2);
    assert_eq!(s.by_action["picking-up"], 2);
    assert_eq!(s.by_object["milk"], 4);
    assert_eq!(s.count_is_a(FailureClass::LowLevel), 4);
    assert_eq!(s.count_is_a(FailureClass::Navigation), 2);
    assert_eq!(s.count_object_is_a("milk", FailureClass::Manipulation), 2);
    let mut merged = FailureStats::from_trees([&tree]);
    merged.merge(&FailureStats::from_trees([&tree]));
    assert_eq!(merged, s);
    let json = serde_json::to_value(&s).unwrap();
    assert_eq!(json["by_class"]["navigation-goal-in-collision"], 2);
}

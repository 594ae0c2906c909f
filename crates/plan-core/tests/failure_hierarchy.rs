//! The failure classes of the paper and CRAM and their is-a relation.

use prospect_plan_core::FailureClass as F;

#[test]
fn the_papers_classes_have_the_right_parents() {
    let cases = [
        (F::PerceptionObjectNotFound, [F::Perception, F::LowLevel]),
        (F::ObjectNowhereToBeFound, [F::Perception, F::HighLevel]),
        (F::NavigationPoseUnreachable, [F::Navigation, F::LowLevel]),
        (F::NavigationGoalInCollision, [F::Navigation, F::LowLevel]),
        (F::NavigationGoalNotReached, [F::Navigation, F::LowLevel]),
        (F::PtuGoalUnreachable, [F::Perception, F::LowLevel]),
        (
            F::ManipulationPoseUnreachable,
            [F::Manipulation, F::LowLevel],
        ),
        (
            F::ManipulationGoalNotReached,
            [F::Manipulation, F::LowLevel],
        ),
        (
            F::ManipulationGoalInCollision,
            [F::Manipulation, F::LowLevel],
        ),
        (F::GripperClosedCompletely, [F::Manipulation, F::LowLevel]),
        (F::ObjectUnreachable, [F::Manipulation, F::HighLevel]),
        (F::ObjectUnfetchable, [F::Manipulation, F::HighLevel]),
        (F::ObjectUndeliverable, [F::Manipulation, F::HighLevel]),
    ];
    for (class, parents) in cases {
        for p in parents {
            assert!(class.is_a(p), "{class} is a {p}");
        }
        assert!(class.is_a(F::PlanFailure));
        assert!(class.is_a(class));
        assert!(class.is_recoverable());
    }
    assert!(!F::NavigationGoalInCollision.is_a(F::HighLevel));
    assert!(!F::ObjectUnfetchable.is_a(F::LowLevel));
    assert!(!F::GripperClosedCompletely.is_a(F::Navigation));
    assert!(!F::AuthoringError.is_a(F::PlanFailure));
}

#[test]
fn names_round_trip_and_paper_aliases_parse() {
    for c in F::ALL {
        assert_eq!(c.name().parse::<F>(), Ok(*c));
        assert_eq!(c.paper_name().parse::<F>(), Ok(*c));
        let json = serde_json::to_string(c).unwrap();
        assert_eq!(serde_json::from_str::<F>(&json).unwrap(), *c);
    }
    assert_eq!(
        "navigation-pose-in-collision".parse(),
        Ok(F::NavigationGoalInCollision)
    );
    assert!("no-such-failure".parse::<F>().is_err());
}

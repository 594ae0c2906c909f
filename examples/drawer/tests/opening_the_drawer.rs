//! Projection chooses the base pose and the arm; execution with the
//! choice opens the drawer without a failure; the choice is the same on
//! one and two threads.

use prospect_designators::Designator;
use prospect_example_drawer::failures::{HANDLE_UNREACHABLE, PULL_BLOCKED};
use prospect_example_drawer::{DrawerParams, DrawerRun, Kitchen, program};
use prospect_introspect::FailureStats;
use prospect_plan_core::{FailureClass, Report};
use prospect_world::BasePose;

const START: BasePose = BasePose {
    x: -0.2,
    y: 0.3,
    yaw: 0.0,
};

pub(crate) fn open(seed: u64) -> Report<DrawerRun> {
    let run = DrawerRun::new(Kitchen::builtin().unwrap(), START, seed).unwrap();
    program()
        .perform(run, Designator::action("opening-projected"))
        .unwrap()
}

#[test]
fn projection_chooses_and_execution_succeeds_with_the_choice() {
    // Seed 4: the chosen rollout recovered from failures before it
    // succeeded; the execution repeats only its successful attempt.
    let report = open(4);
    assert!(report.outcome.is_ok(), "{}", report.tree);
    let record = &report.state.projections[0];
    let best = record.best().expect("a rollout succeeded");
    // The cheapest successful rollout was chosen.
    let chosen = record.chosen_rollout().unwrap();
    assert!(
        record
            .rollouts
            .iter()
            .filter_map(|r| r.cost)
            .all(|c| c >= chosen.cost.unwrap())
    );
    // Execution stood where projection chose, pulled with the chosen arm,
    // and nothing failed.
    let executed = DrawerParams::from_tree(&report.tree).unwrap();
    assert_eq!(&executed, best);
    assert_eq!(
        FailureStats::from_trees([&report.tree]).total,
        0,
        "{}",
        report.tree
    );
    assert!(chosen.failures.total > 0);
    assert!(report.end.sim < chosen.sim_time);
}

#[test]
fn the_same_choice_on_one_and_two_threads() {
    let choose = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let report = pool.install(|| open(4));
        let record = &report.state.projections[0];
        let outcomes: Vec<String> = record
            .rollouts
            .iter()
            .map(|r| r.outcome.to_string())
            .collect();
        (record.chosen, record.best().cloned(), outcomes)
    };
    let one = choose(1);
    assert!(one.1.is_some());
    assert_eq!(choose(2), one);
}

#[test]
fn rollouts_fail_with_the_paper_s_classes_and_the_domain_s_and_recover() {
    let report = open(4);
    let record = &report.state.projections[0];
    let mut stats = FailureStats::default();
    for r in &record.rollouts {
        stats.merge(&r.failures);
    }
    for class in [
        FailureClass::NavigationGoalInCollision,
        FailureClass::ManipulationPoseUnreachable,
        FailureClass::ManipulationGoalInCollision,
        HANDLE_UNREACHABLE,
        PULL_BLOCKED,
    ] {
        assert!(stats.count_is_a(class) > 0, "no {class}: {stats:?}");
    }
    let known = [
        FailureClass::NavigationGoalInCollision,
        FailureClass::ManipulationPoseUnreachable,
        FailureClass::ManipulationGoalInCollision,
        FailureClass::ObjectUnreachable,
        HANDLE_UNREACHABLE,
        PULL_BLOCKED,
    ];
    assert!(
        stats.by_class.keys().all(|c| known.contains(c)),
        "{stats:?}"
    );
    // Some rollout succeeded after failures: the plan's recovery.
    assert!(
        record
            .rollouts
            .iter()
            .any(|r| r.outcome.is_success() && r.failures.total > 0)
    );
}

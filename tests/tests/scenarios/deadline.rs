//! The projection deadline: a wall-clock budget for a robot that must
//! decide in time. A deadline that has already passed runs one batch,
//! whose rollouts fail at their first motion, and chooses nothing (the transport falls back to the plan's own reasoning);
//! a deadline nothing reaches changes nothing.

use std::sync::Arc;
use std::time::Duration;

use prospect_designators::Designator;
use prospect_fetch_deliver::projected::{ProjectRequest, project};
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings};
use serde_json::Value;

use crate::common::{self, without_wall_times};

fn milk(domain: &Domain) -> (Designator, Designator) {
    prospect_fetch_deliver::plans::projection_inputs(&domain.scene, "milk").unwrap()
}

#[test]
fn a_passed_deadline_runs_one_batch_and_chooses_nothing() {
    let domain = Domain::new(common::breakfast()).unwrap();
    let (object, target) = milk(&domain);
    let settings = ProjectionSettings {
        deadline: Some(Duration::ZERO),
        ..ProjectionSettings::default()
    };
    let p = project(
        &domain,
        &domain.scene.initial,
        &object,
        &target,
        ProjectRequest::new(&settings, 3),
    );
    assert_eq!(p.rollouts.len(), settings.rollouts, "one batch, no more");
    assert!(p.chosen.is_none());
    // The first batch runs, every rollout failing at its first motion.
    for r in &p.rollouts {
        assert!(
            matches!(
                r.outcome,
                prospect_projection::RolloutOutcome::Failed { .. }
            ),
            "{}",
            r.outcome
        );
    }
    // The scenario still runs: each transport falls back to the plan's own
    // reasoning, as when every rollout fails.
    let run = run_scenario(&domain, RunOptions::new(3).projecting(Some(settings))).unwrap();
    assert_eq!(run.transports.len(), 5);
    assert!(run.projections.iter().all(|p| p.chosen.is_none()));
    assert!(run.transports.iter().any(|t| t.success));
}

#[test]
fn a_deadline_nothing_reaches_changes_nothing() {
    let domain: Arc<Domain> = Domain::new(common::breakfast()).unwrap();
    let json = |deadline| {
        let settings = ProjectionSettings {
            deadline,
            ..ProjectionSettings::default()
        };
        let run = run_scenario(&domain, RunOptions::new(4).projecting(Some(settings))).unwrap();
        let v: Value = serde_json::to_value(&run).unwrap();
        serde_json::to_string(&without_wall_times(v)).unwrap()
    };
    assert_eq!(json(None), json(Some(Duration::from_secs(3600))));
}

#[test]
fn a_rollout_running_at_the_deadline_fails_at_its_next_motion() {
    use prospect_fetch_deliver::process_module::ProcessModules;
    use prospect_fetch_deliver::projection::Projection;
    use prospect_plan_core::FailureClass;

    let domain = Domain::new(common::breakfast()).unwrap();
    let fresh = || {
        Projection::new(
            domain.scene.initial.fork(),
            domain.kinematics.clone(),
            domain.scene.timing.clone(),
        )
    };
    let here = domain.scene.initial.state().base;
    assert!(fresh().with_deadline(None).navigate(here).is_ok());
    let mut late = fresh().with_deadline(Some(std::time::Instant::now()));
    let f = late.navigate(here).unwrap_err();
    assert_eq!(f.class, FailureClass::PlanFailure);
    assert!(f.message.contains("deadline"), "{}", f.message);
    assert!(late.park_arms().is_err() && late.set_gripper("right", 0.05).is_err());
}

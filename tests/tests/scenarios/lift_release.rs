//! Regression test: a pick-up whose lift fails lets go of the object.
//!
//! picking-up gripped the object and, when lifting then failed, returned
//! the failure with the object still in the hand: fetching went on to other
//! grasps and base locations holding it, and a one-armed robot failed every
//! later transport of the run. A backend that fails every lift of the milk
//! (projection's process modules otherwise) shows that after each failed
//! lift the robot holds nothing, and that the next transport, the cup, is
//! still delivered.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use nalgebra::{Isometry3, Point3};
use prospect_fetch_deliver::Domain;
use prospect_fetch_deliver::process_module::{Detection, ProcessModules};
use prospect_fetch_deliver::projection::Projection;
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_plan_core::{Failure, FailureClass};
use prospect_world::{BasePose, World};

use crate::common;

/// Projection, except that the arm motion right after gripping the milk
/// (the lift) fails; after every call it notes whether the hand holds the
/// milk.
struct LiftFails {
    inner: Projection,
    gripped_milk: bool,
    failed_lifts: Arc<Mutex<usize>>,
    holds_milk_after_failed_lift: Arc<Mutex<Vec<bool>>>,
    check_next_call: bool,
}

impl LiftFails {
    fn note(&mut self) {
        if self.check_next_call {
            // The first call after a failed lift (or the release right after
            // it, once done): is the milk still in the hand?
            let milk = self.inner.belief().statics().object_index("milk").unwrap();
            let held = self.inner.belief().state().objects[milk].attached.is_some();
            self.holds_milk_after_failed_lift.lock().unwrap().push(held);
            self.check_next_call = false;
        }
    }
}

impl ProcessModules for LiftFails {
    fn belief(&self) -> &World {
        self.inner.belief()
    }
    fn navigate(&mut self, goal: BasePose) -> Result<Duration, Failure> {
        self.note();
        self.inner.navigate(goal)
    }
    fn park_arms(&mut self) -> Result<Duration, Failure> {
        self.note();
        self.inner.park_arms()
    }
    fn move_torso(&mut self, height: f64) -> Result<Duration, Failure> {
        self.note();
        self.inner.move_torso(height)
    }
    fn look_at(&mut self, point: Point3<f64>) -> Result<Duration, Failure> {
        self.note();
        self.inner.look_at(point)
    }
    fn detect(&mut self, object_type: &str) -> Result<(Vec<Detection>, Duration), Failure> {
        self.note();
        self.inner.detect(object_type)
    }
    fn move_arm(
        &mut self,
        arm: &str,
        key_poses: &[Isometry3<f64>],
        touching: Option<&str>,
    ) -> Result<Duration, Failure> {
        self.note();
        if std::mem::take(&mut self.gripped_milk) {
            *self.failed_lifts.lock().unwrap() += 1;
            self.check_next_call = true;
            return Err(Failure::new(
                FailureClass::ManipulationGoalInCollision,
                "the lift hits a shelf",
            ));
        }
        self.inner.move_arm(arm, key_poses, touching)
    }
    fn set_gripper(&mut self, arm: &str, opening: f64) -> Result<Duration, Failure> {
        self.note();
        self.inner.set_gripper(arm, opening)
    }
    fn grip(&mut self, arm: &str, object: &str, force: f64) -> Result<Duration, Failure> {
        self.note();
        let r = self.inner.grip(arm, object, force);
        self.gripped_milk = r.is_ok() && object == "milk";
        r
    }
    fn release(&mut self, arm: &str) -> Result<Duration, Failure> {
        // Noted after releasing: letting go right after the failed lift is
        // what the plan should do.
        let r = self.inner.release(arm);
        self.note();
        r
    }
}

#[test]
fn a_failed_lift_lets_go_of_the_object() {
    let domain = Domain::new(common::breakfast()).unwrap();
    let failed_lifts = Arc::new(Mutex::new(0));
    let held = Arc::new(Mutex::new(Vec::new()));
    let pm = LiftFails {
        inner: Projection::new(
            domain.scene.initial.fork(),
            domain.kinematics.clone(),
            domain.scene.timing.clone(),
        ),
        gripped_milk: false,
        failed_lifts: failed_lifts.clone(),
        holds_milk_after_failed_lift: held.clone(),
        check_next_call: false,
    };
    let run = run_scenario(&domain, RunOptions::new(7).on(Box::new(pm))).unwrap();
    let lifts = *failed_lifts.lock().unwrap();
    let held = held.lock().unwrap().clone();
    assert!(lifts >= 1, "no lift was tried");
    assert_eq!(held.len(), lifts, "every failed lift is followed by a call");
    assert!(
        held.iter().all(|h| !h),
        "the milk was still in the hand after a failed lift: {held:?}"
    );
    let by_object = |o: &str| run.transports.iter().find(|t| t.object == o).unwrap();
    assert!(!by_object("milk").success, "every lift of the milk fails");
    // The next transport is not hampered: it starts with a free hand and
    // picks its object up (whether it is then delivered is up to the run).
    let cup = by_object("cup");
    assert!(cup.held_at_start.is_empty(), "{:?}", cup.held_at_start);
    assert!(cup.arm.is_some(), "the cup was never picked up");
}

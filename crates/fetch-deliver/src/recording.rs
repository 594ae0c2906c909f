//! The hook through which recorders (MCAP, see `prospect-record`) see what
//! the robot did: a [`KeyPoseRecorder`] is told the world after every
//! process-module call (the key pose it teleported to, or where it stopped
//! on failure), with the failure if there was one; [`Recorded`] wraps any
//! process modules and tells it. A [`RecorderFactory`] hands one recorder
//! (and one task-tree observer) to each rollout of a projection.
//!
//! Nothing here runs unless a run is given a factory: a run without one
//! builds the same process modules and the same `RunConfig` as before, so
//! recording costs nothing when it is off.

use std::sync::Arc;
use std::time::Duration;

use nalgebra::{Isometry3, Point3};
use prospect_plan_core::{Failure, Observer};
use prospect_world::{BasePose, World};

use crate::process_module::{Detection, ProcessModules};

/// Which process-module call a [`MotionEvent`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// `navigate`.
    Navigate,
    /// `park_arms`.
    ParkArms,
    /// `move_torso`.
    MoveTorso,
    /// `look_at`.
    LookAt,
    /// `detect`.
    Detect,
    /// `move_arm`.
    MoveArm,
    /// `set_gripper`.
    SetGripper,
    /// `grip`.
    Grip,
    /// `release`.
    Release,
}

impl Motion {
    /// The call's name (`navigate`, `move-arm`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Motion::Navigate => "navigate",
            Motion::ParkArms => "park-arms",
            Motion::MoveTorso => "move-torso",
            Motion::LookAt => "look-at",
            Motion::Detect => "detect",
            Motion::MoveArm => "move-arm",
            Motion::SetGripper => "set-gripper",
            Motion::Grip => "grip",
            Motion::Release => "release",
        }
    }
}

/// One process-module call, after it returned.
#[derive(Debug)]
pub struct MotionEvent<'a> {
    /// Which call.
    pub motion: Motion,
    /// The world the call acted on, as it left it: the truth in simulated
    /// reality, the belief fork in projection.
    pub world: &'a World,
    /// Its targets in the world frame: the base goal (as a pose at floor
    /// height) for `navigate`, the key poses for `move_arm`, the point for
    /// `look_at`; empty otherwise.
    pub targets: &'a [Isometry3<f64>],
    /// The simulated time the call takes (zero when it failed).
    pub duration: Duration,
    /// Why it failed, if it did.
    pub failure: Option<&'a Failure>,
}

/// Told about every process-module call of one run (the reality of a
/// scenario run, or one rollout). Calls come in the order the plan made
/// them; the run's task-tree observer (given beside it) tells the time.
pub trait KeyPoseRecorder: Send {
    /// One call returned.
    fn motion(&mut self, event: &MotionEvent<'_>);
}

/// What one recorded run gets: the key-pose recorder and the task-tree
/// observer.
pub struct RunRecorder {
    /// Told about every process-module call.
    pub key_poses: Box<dyn KeyPoseRecorder>,
    /// Told about every task status change.
    pub observer: Box<dyn Observer>,
}

impl std::fmt::Debug for RunRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("RunRecorder")
    }
}

/// Which projection a rollout belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectionContext {
    /// The projection's index in its run (0 for the first transport's).
    pub index: usize,
    /// The object it projects for.
    pub object: String,
    /// The run's simulated time when it projected (seconds): a rollout's
    /// clock starts at zero, a recorder shifts it by this to lay the rollout
    /// beside the execution it predicts.
    pub sim_start_s: f64,
}

/// Makes the recorders of rollouts. Called on the rollout's thread, once
/// per rollout; `belief` is the fork the rollout starts from.
pub trait RecorderFactory: Send + Sync {
    /// The recorder of rollout `index` of `projection`.
    fn rollout(
        &self,
        projection: &ProjectionContext,
        index: usize,
        belief: &World,
    ) -> Option<RunRecorder>;
}

/// Process modules that tell a [`KeyPoseRecorder`] about every call of the
/// process modules they wrap; they behave exactly as those.
pub struct Recorded {
    inner: Box<dyn ProcessModules>,
    recorder: Box<dyn KeyPoseRecorder>,
    rollouts: Option<Arc<dyn RecorderFactory>>,
}

impl std::fmt::Debug for Recorded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Recorded")
    }
}

impl Recorded {
    /// `inner`, recorded by `recorder`; the projections of the run (if it
    /// projects) are recorded by `rollouts`.
    pub fn new(
        inner: Box<dyn ProcessModules>,
        recorder: Box<dyn KeyPoseRecorder>,
        rollouts: Option<Arc<dyn RecorderFactory>>,
    ) -> Recorded {
        Recorded {
            inner,
            recorder,
            rollouts,
        }
    }

    fn tell<T>(
        &mut self,
        motion: Motion,
        targets: &[Isometry3<f64>],
        result: Result<T, Failure>,
        duration: impl Fn(&T) -> Duration,
    ) -> Result<T, Failure> {
        let world = self.inner.truth().unwrap_or(self.inner.belief());
        self.recorder.motion(&MotionEvent {
            motion,
            world,
            targets,
            duration: result.as_ref().map_or(Duration::ZERO, &duration),
            failure: result.as_ref().err(),
        });
        result
    }
}

fn base_target(goal: BasePose) -> Isometry3<f64> {
    Isometry3::new(
        nalgebra::Vector3::new(goal.x, goal.y, 0.0),
        nalgebra::Vector3::z() * goal.yaw,
    )
}

impl ProcessModules for Recorded {
    fn belief(&self) -> &World {
        self.inner.belief()
    }

    fn truth(&self) -> Option<&World> {
        self.inner.truth()
    }

    fn rollout_recorders(&self) -> Option<&Arc<dyn RecorderFactory>> {
        self.rollouts.as_ref()
    }

    fn navigate(&mut self, goal: BasePose) -> Result<Duration, Failure> {
        let r = self.inner.navigate(goal);
        self.tell(Motion::Navigate, &[base_target(goal)], r, |d| *d)
    }

    fn park_arms(&mut self) -> Result<Duration, Failure> {
        let r = self.inner.park_arms();
        self.tell(Motion::ParkArms, &[], r, |d| *d)
    }

    fn move_torso(&mut self, height: f64) -> Result<Duration, Failure> {
        let r = self.inner.move_torso(height);
        self.tell(Motion::MoveTorso, &[], r, |d| *d)
    }

    fn look_at(&mut self, point: Point3<f64>) -> Result<Duration, Failure> {
        let r = self.inner.look_at(point);
        self.tell(
            Motion::LookAt,
            &[Isometry3::translation(point.x, point.y, point.z)],
            r,
            |d| *d,
        )
    }

    fn detect(&mut self, object_type: &str) -> Result<(Vec<Detection>, Duration), Failure> {
        let r = self.inner.detect(object_type);
        self.tell(Motion::Detect, &[], r, |(_, d)| *d)
    }

    fn move_arm(
        &mut self,
        arm: &str,
        key_poses: &[Isometry3<f64>],
        touching: Option<&str>,
    ) -> Result<Duration, Failure> {
        let r = self.inner.move_arm(arm, key_poses, touching);
        self.tell(Motion::MoveArm, key_poses, r, |d| *d)
    }

    fn set_gripper(&mut self, arm: &str, opening: f64) -> Result<Duration, Failure> {
        let r = self.inner.set_gripper(arm, opening);
        self.tell(Motion::SetGripper, &[], r, |d| *d)
    }

    fn grip(&mut self, arm: &str, object: &str, force: f64) -> Result<Duration, Failure> {
        let r = self.inner.grip(arm, object, force);
        self.tell(Motion::Grip, &[], r, |d| *d)
    }

    fn release(&mut self, arm: &str) -> Result<Duration, Failure> {
        let r = self.inner.release(arm);
        self.tell(Motion::Release, &[], r, |d| *d)
    }
}

/// What a recorded scenario run is given: the recorder of the reality and
/// the factory of its rollouts' recorders.
pub struct ScenarioRecorders {
    /// The reality's recorder.
    pub reality: RunRecorder,
    /// The rollouts' recorders.
    pub rollouts: Arc<dyn RecorderFactory>,
}

impl std::fmt::Debug for ScenarioRecorders {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ScenarioRecorders")
    }
}

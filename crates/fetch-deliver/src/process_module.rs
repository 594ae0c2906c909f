//! The process modules: the one interface through which plans move the robot
//! and sense the world. Two implementations ship with prospect —
//! [`Projection`](crate::projection::Projection) (teleporting through key
//! poses in a fork of the belief world) and
//! [`SimulatedReality`](crate::reality::SimulatedReality) (a ground-truth
//! world that plans cannot read) — and a real robot is a third, written by
//! its user:
//!
//! ```
//! use std::time::Duration;
//! use nalgebra::{Isometry3, Point3};
//! use prospect_fetch_deliver::process_module::{Detection, ProcessModules};
//! use prospect_plan_core::{Failure, FailureClass};
//! use prospect_world::{BasePose, World};
//!
//! /// A real robot: each call forwards to the robot's drivers (here: a log)
//! /// and keeps the belief world in step with what the robot reports.
//! struct MyRobot { belief: World, log: Vec<String> }
//!
//! impl ProcessModules for MyRobot {
//!     fn belief(&self) -> &World { &self.belief }
//!     fn navigate(&mut self, goal: BasePose) -> Result<Duration, Failure> {
//!         self.log.push(format!("drive to {goal:?}"));   // send the goal, wait for the result
//!         self.belief.set_base(goal.x, goal.y, goal.yaw)  // then read back the localised pose
//!             .map_err(|e| Failure::new(FailureClass::NavigationGoalNotReached, e.to_string()))?;
//!         Ok(Duration::from_secs(10))
//!     }
//!     fn park_arms(&mut self) -> Result<Duration, Failure> { Ok(Duration::from_secs(2)) }
//!     fn move_torso(&mut self, _h: f64) -> Result<Duration, Failure> { Ok(Duration::ZERO) }
//!     fn look_at(&mut self, _p: Point3<f64>) -> Result<Duration, Failure> { Ok(Duration::ZERO) }
//!     fn detect(&mut self, object_type: &str) -> Result<(Vec<Detection>, Duration), Failure> {
//!         Err(Failure::new(FailureClass::PerceptionObjectNotFound, format!("no {object_type}")))
//!     }
//!     fn move_arm(&mut self, _arm: &str, _poses: &[Isometry3<f64>], _touch: Option<&str>) -> Result<Duration, Failure> {
//!         Err(Failure::new(FailureClass::ManipulationPoseUnreachable, "not wired yet"))
//!     }
//!     fn set_gripper(&mut self, _arm: &str, _opening: f64) -> Result<Duration, Failure> { Ok(Duration::ZERO) }
//!     fn grip(&mut self, _arm: &str, _object: &str, _force: f64) -> Result<Duration, Failure> { Ok(Duration::ZERO) }
//!     fn release(&mut self, _arm: &str) -> Result<Duration, Failure> { Ok(Duration::ZERO) }
//! }
//! ```
//!
//! Every call returns how long the motion took on the simulated clock (or,
//! on a real robot, how long it did take); plans wait that long, so parallel
//! branches overlap in time as they would on the robot. Failures are values
//! with the paper's classes and their details (colliding links, IK residual).

use std::time::Duration;

use nalgebra::{Isometry3, Point3};
use prospect_plan_core::Failure;
use prospect_world::{BasePose, World};

/// One object the perception system reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// Which object (its name in the scene; the perception system's track id).
    pub object: String,
    /// Its type.
    pub object_type: String,
    /// Its perceived pose (world frame).
    pub pose: Isometry3<f64>,
}

/// The low-level motions and percepts plans are made of.
pub trait ProcessModules: Send {
    /// The robot's belief state: the robot's own configuration as it knows
    /// it, and the objects where it last perceived them. Plans and reasoning
    /// rules read only this.
    fn belief(&self) -> &World;

    /// The ground truth, if this backend simulates one (for judging runs,
    /// never read by plans). `None` by default.
    fn truth(&self) -> Option<&World> {
        None
    }

    /// Who records the rollouts of this run's projections, if the run is
    /// recorded (see [`crate::recording`]). `None` by default.
    fn rollout_recorders(&self) -> Option<&std::sync::Arc<dyn crate::recording::RecorderFactory>> {
        None
    }

    /// Drives the base to `goal`.
    fn navigate(&mut self, goal: BasePose) -> Result<Duration, Failure>;

    /// Moves every arm to its park pose (what it holds comes along).
    fn park_arms(&mut self) -> Result<Duration, Failure>;

    /// Moves the torso to `height` (the torso joint's value).
    fn move_torso(&mut self, height: f64) -> Result<Duration, Failure>;

    /// Points the camera at `point` (world frame).
    fn look_at(&mut self, point: Point3<f64>) -> Result<Duration, Failure>;

    /// Detects the visible objects of `object_type`, updating the belief
    /// state with what was seen.
    fn detect(&mut self, object_type: &str) -> Result<(Vec<Detection>, Duration), Failure>;

    /// Moves the tool of `arm` through `key_poses` (world frame), checking
    /// reachability and collisions at each; `touching` names an object the
    /// gripper may touch (the one being grasped or placed).
    fn move_arm(
        &mut self,
        arm: &str,
        key_poses: &[Isometry3<f64>],
        touching: Option<&str>,
    ) -> Result<Duration, Failure>;

    /// Opens the gripper of `arm` to `opening` metres.
    fn set_gripper(&mut self, arm: &str, opening: f64) -> Result<Duration, Failure>;

    /// Closes the gripper of `arm` on `object` with `force` newtons and
    /// attaches it.
    fn grip(&mut self, arm: &str, object: &str, force: f64) -> Result<Duration, Failure>;

    /// Opens the gripper of `arm` and lets go of what it holds.
    fn release(&mut self, arm: &str) -> Result<Duration, Failure>;
}

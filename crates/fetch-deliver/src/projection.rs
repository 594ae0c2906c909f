//! The projection backend: the robot teleports through key poses in a fork
//! of its belief world. Reachability (IK) and collisions are checked at
//! every key pose; nothing sleeps, nothing is logged per step; the durations
//! it returns are estimates from the scene's timing, so a cost function can
//! use them.

use std::sync::Arc;
use std::time::{Duration, Instant};

use nalgebra::{Isometry3, Point3};
use prospect_plan_core::{Failure, FailureClass};
use prospect_world::{BasePose, World};

use crate::noise::Timing;
use crate::process_module::{Detection, ProcessModules};
use crate::teleport::{ARM_MOTION_IK_SEED, IK_ALTERNATIVES, Kinematics, Teleporter, wrap_angle};

/// Process modules that act on a fork of the belief world.
#[derive(Debug)]
pub struct Projection {
    world: World,
    teleporter: Teleporter,
    timing: Timing,
    deadline: Option<Instant>,
}

/// The simulated time of driving from `from` to `to`: turn, drive, turn.
pub fn drive_duration(timing: &Timing, from: BasePose, to: BasePose) -> Duration {
    let (dx, dy) = (to.x - from.x, to.y - from.y);
    let distance = (dx * dx + dy * dy).sqrt();
    let turning = if distance > 1e-3 {
        let heading = dy.atan2(dx);
        wrap_angle(heading - from.yaw).abs() + wrap_angle(to.yaw - heading).abs()
    } else {
        wrap_angle(to.yaw - from.yaw).abs()
    };
    secs(distance / timing.drive_speed_mps + turning / timing.turn_speed_radps)
}

pub(crate) fn secs(s: f64) -> Duration {
    // Saturating: a NaN or negative time is zero, a huge one the largest duration.
    Duration::try_from_secs_f64(s.max(0.0)).unwrap_or(if s > 0.0 {
        Duration::MAX
    } else {
        Duration::ZERO
    })
}

impl Projection {
    /// Projection on `world` (a fork of the belief). Its motions draw no
    /// random numbers: an arm motion's IK is seeded with
    /// [`ARM_MOTION_IK_SEED`], as reality's is.
    pub fn new(world: World, kinematics: Arc<Kinematics>, timing: Timing) -> Projection {
        let mut teleporter = Teleporter::new(world.statics().clone(), kinematics);
        teleporter.ik_alternatives = IK_ALTERNATIVES;
        Projection {
            world,
            teleporter,
            timing,
            deadline: None,
        }
    }

    /// Fails every motion started after `deadline` with `plan-failure`
    /// (see [`ProjectionSettings::deadline`](crate::ProjectionSettings::deadline));
    /// `None` never does.
    pub fn with_deadline(mut self, deadline: Option<Instant>) -> Projection {
        self.deadline = deadline;
        self
    }

    /// `Err` once the deadline has passed.
    fn on_time(&self) -> Result<(), Failure> {
        match self.deadline {
            Some(d) if Instant::now() >= d => Err(Failure::new(
                FailureClass::PlanFailure,
                "the projection deadline passed",
            )),
            _ => Ok(()),
        }
    }

    /// The world, to correct it from outside (a backend that wraps
    /// projection and reads back what a real robot reports).
    pub fn belief_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// Accepts a key pose only if it stays reachable with the target moved
    /// by `margin_m` in each horizontal direction (see
    /// [`Teleporter::pose_margin_m`]); 0 turns the check off.
    pub fn with_pose_margin(mut self, margin_m: f64) -> Projection {
        self.teleporter.pose_margin_m = margin_m;
        self
    }

    /// The world as projection left it.
    pub fn into_world(self) -> World {
        self.world
    }
}

impl ProcessModules for Projection {
    fn belief(&self) -> &World {
        &self.world
    }

    fn navigate(&mut self, goal: BasePose) -> Result<Duration, Failure> {
        self.on_time()?;
        let from = self.world.state().base;
        self.teleporter
            .place_base(&mut self.world, goal.x, goal.y, goal.yaw)
            .inspect_err(|_| {
                // leave the robot where it was: the navigation stack refuses goals in collision
                let _ = self.world.set_base(from.x, from.y, from.yaw);
            })?;
        Ok(drive_duration(&self.timing, from, goal))
    }

    fn park_arms(&mut self) -> Result<Duration, Failure> {
        self.on_time()?;
        let moved = self.teleporter.park(&mut self.world)?;
        Ok(if moved {
            secs(self.timing.arm_key_pose_s)
        } else {
            Duration::ZERO
        })
    }

    fn move_torso(&mut self, height: f64) -> Result<Duration, Failure> {
        self.on_time()?;
        let moved = self.teleporter.move_torso(&mut self.world, height)?;
        Ok(secs(moved / self.timing.torso_speed_mps))
    }

    fn look_at(&mut self, point: Point3<f64>) -> Result<Duration, Failure> {
        self.on_time()?;
        self.teleporter.aim_camera(&mut self.world, &point)?;
        Ok(secs(self.timing.head_s))
    }

    fn detect(&mut self, object_type: &str) -> Result<(Vec<Detection>, Duration), Failure> {
        self.on_time()?;
        let found = self
            .teleporter
            .visible_objects(&self.world, Some(object_type))?
            .into_iter()
            .map(|(object, pose, _)| Detection {
                object,
                object_type: object_type.to_string(),
                pose,
            })
            .collect();
        detections(found, object_type, &self.timing)
    }

    fn move_arm(
        &mut self,
        arm: &str,
        key_poses: &[Isometry3<f64>],
        touching: Option<&str>,
    ) -> Result<Duration, Failure> {
        self.on_time()?;
        self.teleporter.move_arm(
            &mut self.world,
            arm,
            key_poses,
            touching,
            ARM_MOTION_IK_SEED,
        )?;
        Ok(secs(self.timing.arm_key_pose_s * key_poses.len() as f64))
    }

    fn set_gripper(&mut self, arm: &str, opening: f64) -> Result<Duration, Failure> {
        self.on_time()?;
        self.teleporter
            .gripper(arm)?
            .open_to(&mut self.world, opening)?;
        Ok(secs(self.timing.gripper_s))
    }

    fn grip(&mut self, arm: &str, object: &str, _force: f64) -> Result<Duration, Failure> {
        self.on_time()?;
        let g = self.teleporter.gripper(arm)?;
        self.world
            .attach(object, g.tool)
            .map_err(|e| Failure::new(FailureClass::GripperLowLevel, format!("grip: {e}")))?;
        Ok(secs(self.timing.gripper_s))
    }

    fn release(&mut self, arm: &str) -> Result<Duration, Failure> {
        self.on_time()?;
        let g = self.teleporter.gripper(arm)?;
        release_from(&mut self.world, g.tool)?;
        g.open_to(&mut self.world, g.max_opening())?;
        Ok(secs(self.timing.gripper_s))
    }
}

/// What a perception call returns: the detections and the time it took, or
/// `perception-object-not-found` when there are none.
pub(crate) fn detections(
    found: Vec<Detection>,
    object_type: &str,
    timing: &Timing,
) -> Result<(Vec<Detection>, Duration), Failure> {
    if found.is_empty() {
        return Err(Failure::new(
            FailureClass::PerceptionObjectNotFound,
            format!("no {object_type} in view"),
        ));
    }
    Ok((found, secs(timing.perception_s)))
}

/// Detaches whatever is attached to link `tool` in `world`.
pub(crate) fn release_from(world: &mut World, tool: &str) -> Result<(), Failure> {
    let statics = world.statics();
    let tool_link = statics.robot().model().link_index(tool);
    let held: Vec<String> = statics
        .objects()
        .iter()
        .zip(&world.state().objects)
        .filter(|(_, s)| s.attached.is_some_and(|a| Some(a.link) == tool_link))
        .map(|(o, _)| o.name.clone())
        .collect();
    for name in held {
        world
            .detach(&name)
            .map_err(|e| Failure::new(FailureClass::GripperLowLevel, format!("release: {e}")))?;
    }
    Ok(())
}

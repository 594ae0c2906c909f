//! The simulated reality: a ground-truth world that plans cannot read. The
//! robot acts in the true world (same IK solver, same collision checks) and
//! perceives it through the scene's noise model: detections are off by a few
//! centimetres (less when closer) and their x axis may flip; driving ends a
//! little off the goal; a grasp slips when the believed pose was too far
//! from the truth (`gripper-closed-completely`), a failure projection does
//! not model. A simulated clock gives the execution time.
//!
//! The belief world is what the plans see: the robot's own configuration
//! (its localisation and joint encoders are exact) and the objects where they
//! were last perceived. Objects not yet perceived are not in the belief at
//! all: they stand far below the floor until a detection places them.

use std::sync::Arc;
use std::time::Duration;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use prospect_plan_core::{Failure, FailureClass};
use prospect_world::{BasePose, World};

use crate::noise::{NoiseModel, Timing};
use crate::process_module::{Detection, ProcessModules};
use crate::projection::{detections, drive_duration, release_from, secs};
use crate::random::Rng;
use crate::teleport::{IK_ALTERNATIVES, Kinematics, Teleporter};

/// Where the belief keeps objects it has not perceived yet.
pub const UNKNOWN_POSE_Z: f64 = -100.0;

/// Process modules over a hidden ground truth.
#[derive(Debug)]
pub struct SimulatedReality {
    truth: World,
    belief: World,
    teleporter: Teleporter,
    noise: NoiseModel,
    timing: Timing,
    rng: Rng,
}

impl SimulatedReality {
    /// A reality whose ground truth is `truth`, with noise drawn from `seed`.
    /// The belief starts with the robot as it truly is and no object known.
    pub fn new(
        truth: World,
        kinematics: Arc<Kinematics>,
        noise: NoiseModel,
        timing: Timing,
        seed: u64,
    ) -> SimulatedReality {
        let mut belief = truth.fork();
        let names: Vec<String> = truth
            .statics()
            .objects()
            .iter()
            .map(|o| o.name.clone())
            .collect();
        for (i, name) in names.iter().enumerate() {
            // Unknown objects: far below the floor, apart from each other.
            let _ = belief.set_object_pose(
                name,
                Isometry3::translation(10.0 * i as f64, 0.0, UNKNOWN_POSE_Z),
            );
        }
        let mut teleporter = Teleporter::new(truth.statics().clone(), kinematics);
        teleporter.ik_alternatives = IK_ALTERNATIVES;
        SimulatedReality {
            truth,
            belief,
            teleporter,
            noise,
            timing,
            rng: Rng::new(seed),
        }
    }

    /// Copies the robot's true configuration into the belief (exact
    /// localisation and joint encoders).
    fn sync_robot(&mut self) -> Result<(), Failure> {
        let mut state = self.belief.state().clone();
        state.base = self.truth.state().base;
        state.q.clone_from(&self.truth.state().q);
        self.belief
            .set_state(state)
            .map_err(|e| Failure::new(FailureClass::Simple, format!("belief: {e}")))
    }

    fn perceived_pose(&mut self, truth: &Isometry3<f64>, distance: f64) -> Isometry3<f64> {
        let p = &self.noise.perception;
        let sigma = p.position_sigma(distance);
        let (dx, dy) = (self.rng.normal(sigma), self.rng.normal(sigma));
        let mut dyaw = self.rng.normal(p.yaw_sigma_rad);
        if self.rng.chance(p.axis_flip_probability) {
            dyaw += std::f64::consts::PI;
        }
        let t = truth.translation.vector;
        Isometry3::from_parts(
            Translation3::new(t.x + dx, t.y + dy, t.z),
            UnitQuaternion::from_euler_angles(0.0, 0.0, dyaw) * truth.rotation,
        )
    }
}

impl ProcessModules for SimulatedReality {
    fn belief(&self) -> &World {
        &self.belief
    }

    fn truth(&self) -> Option<&World> {
        Some(&self.truth)
    }

    fn navigate(&mut self, goal: BasePose) -> Result<Duration, Failure> {
        let from = self.truth.state().base;
        // The navigation stack refuses goals in collision, as projection does.
        self.teleporter
            .place_base(&mut self.truth, goal.x, goal.y, goal.yaw)
            .inspect_err(|_| {
                let _ = self.truth.set_base(from.x, from.y, from.yaw);
            })?;
        // It then stops a little off the goal; if that spot collides it
        // stays at the goal. A robot without a mobile base does not move.
        if self.truth.statics().robot().description().base.is_none() {
            self.sync_robot()?;
            return Ok(Duration::ZERO);
        }
        let b = &self.noise.base;
        let (ex, ey, eyaw) = (
            self.rng.normal(b.position_sigma_m),
            self.rng.normal(b.position_sigma_m),
            self.rng.normal(b.yaw_sigma_rad),
        );
        if self
            .teleporter
            .place_base(&mut self.truth, goal.x + ex, goal.y + ey, goal.yaw + eyaw)
            .is_err()
        {
            let _ = self.truth.set_base(goal.x, goal.y, goal.yaw);
        }
        self.sync_robot()?;
        Ok(drive_duration(&self.timing, from, goal))
    }

    fn park_arms(&mut self) -> Result<Duration, Failure> {
        let moved = self.teleporter.park(&mut self.truth)?;
        self.sync_robot()?;
        Ok(if moved {
            secs(self.timing.arm_key_pose_s)
        } else {
            Duration::ZERO
        })
    }

    fn move_torso(&mut self, height: f64) -> Result<Duration, Failure> {
        let moved = self.teleporter.move_torso(&mut self.truth, height)?;
        self.sync_robot()?;
        Ok(secs(moved / self.timing.torso_speed_mps))
    }

    fn look_at(&mut self, point: Point3<f64>) -> Result<Duration, Failure> {
        self.teleporter.aim_camera(&mut self.truth, &point)?;
        self.sync_robot()?;
        Ok(secs(self.timing.head_s))
    }

    fn detect(&mut self, object_type: &str) -> Result<(Vec<Detection>, Duration), Failure> {
        // The camera's view enters the belief whole: objects of other types
        // in view are obstacles the arm plans around (as a robot's
        // collision map holds whatever its camera saw), though only those
        // of `object_type` are reported. Objects in a gripper stay there.
        let mut found = Vec::new();
        for (name, truth, distance) in self.teleporter.visible_objects(&self.truth, None)? {
            let i = self
                .truth
                .statics()
                .object_index(&name)
                .map_err(|e| Failure::new(FailureClass::Simple, e.to_string()))?;
            let wanted = self.truth.statics().objects()[i].kind == object_type;
            if !wanted && self.truth.state().objects[i].attached.is_some() {
                continue;
            }
            if self.rng.chance(self.noise.perception.miss_probability) {
                continue;
            }
            let pose = self.perceived_pose(&truth, distance);
            self.belief
                .set_object_pose(&name, pose)
                .map_err(|e| Failure::new(FailureClass::Simple, e.to_string()))?;
            if wanted {
                found.push(Detection {
                    object: name,
                    object_type: object_type.to_string(),
                    pose,
                });
            }
        }
        detections(found, object_type, &self.timing)
    }

    fn move_arm(
        &mut self,
        arm: &str,
        key_poses: &[Isometry3<f64>],
        touching: Option<&str>,
    ) -> Result<Duration, Failure> {
        // The robot plans the motion in its belief (IK, and a collision-free
        // solution among several against what it has perceived), then
        // carries the planned configurations out in the ground truth, which
        // judges their collisions.
        let seed = self.rng.next_u64();
        let mut planned = self.belief.fork();
        let mut trail = Vec::new();
        let plan = self.teleporter.move_arm_with(
            &mut planned,
            arm,
            key_poses,
            touching,
            seed,
            Some(&mut trail),
        );
        let r = self
            .teleporter
            .replay_arm(&mut self.truth, arm, &trail, touching);
        self.sync_robot()?;
        r?;
        plan?;
        Ok(secs(self.timing.arm_key_pose_s * key_poses.len() as f64))
    }

    fn set_gripper(&mut self, arm: &str, opening: f64) -> Result<Duration, Failure> {
        self.teleporter
            .gripper(arm)?
            .open_to(&mut self.truth, opening)?;
        self.sync_robot()?;
        Ok(secs(self.timing.gripper_s))
    }

    fn grip(&mut self, arm: &str, object: &str, _force: f64) -> Result<Duration, Failure> {
        let g = self.teleporter.gripper(arm)?;
        let err = |e: prospect_world::WorldError| {
            Failure::new(FailureClass::GripperLowLevel, format!("grip: {e}"))
        };
        let truth = self.truth.object_pose(object).map_err(err)?;
        let believed = self.belief.object_pose(object).map_err(err)?;
        let off = (truth.translation.vector - believed.translation.vector)
            .xy()
            .norm();
        // Our objects are symmetric under a half turn about z: a flipped
        // axis changes which side is called "front", not where the fingers go.
        let yaw_off = {
            let a = (truth.rotation.inverse() * believed.rotation).angle();
            a.min((std::f64::consts::PI - a).abs())
        };
        let slip = &self.noise.grasp;
        if off > slip.slip_threshold_m || yaw_off > slip.yaw_threshold_rad {
            g.open_to(&mut self.truth, 0.0)?;
            self.sync_robot()?;
            return Err(Failure::new(
                FailureClass::GripperClosedCompletely,
                format!(
                    "the gripper closed on nothing: {object} was {off:.3} m / {yaw_off:.2} rad off"
                ),
            )
            .with_detail("arm", arm));
        }
        self.truth.attach(object, g.tool).map_err(err)?;
        self.belief.attach(object, g.tool).map_err(err)?;
        Ok(secs(self.timing.gripper_s))
    }

    fn release(&mut self, arm: &str) -> Result<Duration, Failure> {
        let g = self.teleporter.gripper(arm)?;
        release_from(&mut self.truth, g.tool)?;
        release_from(&mut self.belief, g.tool)?;
        g.open_to(&mut self.truth, g.max_opening())?;
        self.sync_robot()?;
        Ok(secs(self.timing.gripper_s))
    }
}

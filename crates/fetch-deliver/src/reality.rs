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
//! were perceived. Objects not yet perceived are not in the belief at
//! all: they stand far below the floor until a detection places them. The
//! robot tracks each object it has not moved since it last saw it: a new
//! detection is fused with the track, weighted by the inverse of each
//! one's variance under the scene's declared perception noise (the robot
//! knows its sensor's precision, not its errors), and expressed in
//! whichever of the detected frame and its half turn is nearer the track
//! (a static object does not turn around: a flipped axis is the
//! detector's, and the objects are symmetric under a half turn). Gripping
//! or releasing an object ends its track.

use std::sync::Arc;
use std::time::Duration;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use prospect_plan_core::{Failure, FailureClass};
use prospect_world::{BasePose, World};

use crate::noise::{NoiseModel, Timing};
use crate::process_module::{Detection, ProcessModules};
use crate::projection::{detections, drive_duration, release_from, secs};
use crate::random::Rng;
use crate::teleport::{ARM_MOTION_IK_SEED, IK_ALTERNATIVES, Kinematics, Teleporter};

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
    /// Per object (the static world's order): the fused estimate since the
    /// robot last moved it, if it has seen it since.
    tracks: Vec<Option<Track>>,
}

/// What the robot knows of a static object from its detections so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    /// The fused pose.
    pub pose: Isometry3<f64>,
    /// The variance of each horizontal coordinate (square metres).
    pub position_var: f64,
    /// The variance of the yaw (square radians).
    pub yaw_var: f64,
}

impl Track {
    /// The track after a detection at `pose` with the variances
    /// `position_var` and `yaw_var`: both estimates weighted by the inverse
    /// of their variances, the detection's yaw first turned by a half turn
    /// when that brings it nearer the track's. A variance of 0 is exact.
    ///
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// use prospect_fetch_deliver::reality::Track;
    /// let t = Track { pose: Isometry3::translation(1.0, 0.0, 0.8), position_var: 1e-4, yaw_var: 1e-3 };
    /// // An equally precise detection 2 cm off, with its axis flipped:
    /// let seen = Isometry3::new(Vector3::new(1.02, 0.0, 0.8), Vector3::z() * std::f64::consts::PI);
    /// let f = t.fused(&seen, 1e-4, 1e-3);
    /// assert!((f.pose.translation.x - 1.01).abs() < 1e-12);
    /// assert!(f.pose.rotation.angle() < 1e-9, "the flip is undone");
    /// assert!((f.position_var - 0.5e-4).abs() < 1e-15);
    /// ```
    pub fn fused(&self, pose: &Isometry3<f64>, position_var: f64, yaw_var: f64) -> Track {
        let weight = |a: f64, b: f64| {
            if a <= 0.0 {
                1.0
            } else if b <= 0.0 {
                0.0
            } else {
                (1.0 / a) / (1.0 / a + 1.0 / b)
            }
        };
        let yaw_of = |p: &Isometry3<f64>| p.rotation.euler_angles().2;
        let track_yaw = yaw_of(&self.pose);
        let mut d = crate::teleport::wrap_angle(yaw_of(pose) - track_yaw);
        if d.abs() > std::f64::consts::FRAC_PI_2 {
            d = crate::teleport::wrap_angle(d + std::f64::consts::PI);
        }
        // The detection's tilt (none, for objects standing upright) is kept.
        let (roll, pitch, _) = pose.rotation.euler_angles();
        let wp = weight(self.position_var, position_var);
        let wy = weight(self.yaw_var, yaw_var);
        let (a, b) = (self.pose.translation.vector, pose.translation.vector);
        let xy = a.xy() * wp + b.xy() * (1.0 - wp);
        let var = |a: f64, b: f64| {
            if a <= 0.0 || b <= 0.0 {
                0.0
            } else {
                1.0 / (1.0 / a + 1.0 / b)
            }
        };
        Track {
            pose: Isometry3::from_parts(
                Translation3::new(xy.x, xy.y, b.z),
                UnitQuaternion::from_euler_angles(roll, pitch, track_yaw + (1.0 - wy) * d),
            ),
            position_var: var(self.position_var, position_var),
            yaw_var: var(self.yaw_var, yaw_var),
        }
    }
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
            tracks: vec![None; names.len()],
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
            let seen = self.perceived_pose(&truth, distance);
            let p = &self.noise.perception;
            let (position_var, yaw_var) =
                (p.position_sigma(distance).powi(2), p.yaw_sigma_rad.powi(2));
            let track = match &self.tracks[i] {
                Some(t) => t.fused(&seen, position_var, yaw_var),
                None => Track {
                    pose: seen,
                    position_var,
                    yaw_var,
                },
            };
            self.tracks[i] = Some(track);
            let pose = track.pose;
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
        let mut planned = self.belief.fork();
        let mut trail = Vec::new();
        let plan = self.teleporter.move_arm_with(
            &mut planned,
            arm,
            key_poses,
            touching,
            ARM_MOTION_IK_SEED,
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
        if let Ok(i) = self.truth.statics().object_index(object) {
            self.tracks[i] = None;
        }
        Ok(secs(self.timing.gripper_s))
    }

    fn release(&mut self, arm: &str) -> Result<Duration, Failure> {
        let g = self.teleporter.gripper(arm)?;
        for (track, o) in self.tracks.iter_mut().zip(&self.truth.state().objects) {
            if o.attached.is_some() {
                *track = None;
            }
        }
        release_from(&mut self.truth, g.tool)?;
        release_from(&mut self.belief, g.tool)?;
        g.open_to(&mut self.truth, g.max_opening())?;
        self.sync_robot()?;
        Ok(secs(self.timing.gripper_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::PerceptionNoise;

    /// A reality of the built-in breakfast with `perception` noise, the
    /// robot looking at each object in turn.
    fn breakfast(perception: PerceptionNoise) -> (SimulatedReality, Vec<(String, String)>) {
        let scene = crate::builtin::breakfast().unwrap();
        let kinematics = Arc::new(Kinematics::new(&scene.statics).unwrap());
        let noise = NoiseModel {
            perception,
            ..NoiseModel::default()
        };
        let objects = scene
            .objects
            .iter()
            .map(|o| (o.name.clone(), o.object_type.clone()))
            .collect();
        let r = SimulatedReality::new(
            scene.initial.fork(),
            kinematics,
            noise,
            Timing::default(),
            3,
        );
        (r, objects)
    }

    #[test]
    fn a_detection_puts_every_object_in_view_into_the_belief() {
        let (mut r, objects) = breakfast(PerceptionNoise::default());
        let mut others_seen = 0;
        for (name, kind) in &objects {
            let p = r.truth.object_pose(name).unwrap().translation.vector;
            if r.look_at(Point3::from(p)).is_err() {
                continue;
            }
            let Ok((found, _)) = r.detect(kind) else {
                continue;
            };
            assert!(
                found.iter().all(|d| &d.object_type == kind),
                "only {kind}s are reported"
            );
            others_seen += objects
                .iter()
                .filter(|(n, k)| k != kind && !found.iter().any(|d| &d.object == n))
                .filter(|(n, _)| {
                    r.belief.object_pose(n).unwrap().translation.z > UNKNOWN_POSE_Z + 1.0
                })
                .count();
        }
        assert!(
            others_seen > 0,
            "no object of another type entered the belief"
        );
    }

    #[test]
    fn re_detections_of_a_static_object_are_fused_and_keep_its_frame() {
        let perception = PerceptionNoise {
            axis_flip_probability: 0.5,
            ..PerceptionNoise::default()
        };
        let (mut r, objects) = breakfast(perception);
        let (name, kind) = objects
            .iter()
            .find(|(n, k)| {
                let p = r.truth.object_pose(n).unwrap().translation.vector;
                r.look_at(Point3::from(p)).is_ok()
                    && r.detect(k)
                        .is_ok_and(|(f, _)| f.iter().any(|d| &d.object == n))
            })
            .cloned()
            .unwrap();
        let i = r.truth.statics().object_index(&name).unwrap();
        let first = r.tracks[i].unwrap();
        let truth = r.truth.object_pose(&name).unwrap();
        let off = |p: &Isometry3<f64>| {
            (p.translation.vector - truth.translation.vector)
                .xy()
                .norm()
        };
        let mut last = first;
        for _ in 0..30 {
            r.detect(&kind).unwrap();
            let t = r.tracks[i].unwrap();
            assert!(
                t.position_var < last.position_var,
                "every detection adds information"
            );
            let turned = t.pose.rotation.angle_to(&first.pose.rotation);
            assert!(turned < 0.5, "the frame flipped by {turned} rad");
            assert_eq!(r.belief.object_pose(&name).unwrap(), t.pose);
            last = t;
        }
        assert!(
            off(&last.pose) < 0.01,
            "31 fused detections are {} m off",
            off(&last.pose)
        );
    }
}

//! The noise model of the simulated reality, and the durations of its
//! simulated clock: the `[noise]` and `[timing]` sections of a scene file
//! (docs/scene.md). Projection uses none of it.
//!
//! The defaults follow the paper: perception precise to about 3 cm, better
//! closer up, with object axes that flip at random; a small base error after
//! driving; a grasp that slips when the believed pose is too far off.

use serde::{Deserialize, Serialize};

/// Everything random about the simulated reality.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NoiseModel {
    /// Seed of the reality's noise; each run derives its own from it and its index.
    pub seed: u64,
    /// Perception errors.
    pub perception: PerceptionNoise,
    /// Error of the base pose after driving.
    pub base: BaseNoise,
    /// When a grasp slips.
    pub grasp: GraspNoise,
}

impl Default for NoiseModel {
    fn default() -> Self {
        NoiseModel {
            seed: 20190401,
            perception: PerceptionNoise::default(),
            base: BaseNoise::default(),
            grasp: GraspNoise::default(),
        }
    }
}

/// Errors of a detection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PerceptionNoise {
    /// Standard deviation of the horizontal position error at `reference_distance_m`.
    pub position_sigma_m: f64,
    /// The camera-to-object distance at which the error is `position_sigma_m`;
    /// it scales linearly with the distance.
    pub reference_distance_m: f64,
    /// The error never gets smaller than this.
    pub min_position_sigma_m: f64,
    /// Standard deviation of the yaw error.
    pub yaw_sigma_rad: f64,
    /// Probability that the detected yaw is off by π (the object's x axis flips).
    pub axis_flip_probability: f64,
    /// Probability that a visible object is not detected.
    pub miss_probability: f64,
}

impl Default for PerceptionNoise {
    fn default() -> Self {
        PerceptionNoise {
            position_sigma_m: 0.03,
            reference_distance_m: 2.0,
            min_position_sigma_m: 0.005,
            yaw_sigma_rad: 0.05,
            axis_flip_probability: 0.1,
            miss_probability: 0.0,
        }
    }
}

impl PerceptionNoise {
    /// The position standard deviation at camera distance `d` (metres).
    pub fn position_sigma(&self, d: f64) -> f64 {
        let scale = if self.reference_distance_m > 0.0 {
            d / self.reference_distance_m
        } else {
            1.0
        };
        (self.position_sigma_m * scale).max(self.min_position_sigma_m)
    }
}

/// Error of the base pose after each drive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BaseNoise {
    /// Standard deviation of the position error (each of x, y).
    pub position_sigma_m: f64,
    /// Standard deviation of the heading error.
    pub yaw_sigma_rad: f64,
}

impl Default for BaseNoise {
    fn default() -> Self {
        BaseNoise {
            position_sigma_m: 0.02,
            yaw_sigma_rad: 0.02,
        }
    }
}

/// When a grasp slips (`gripper-closed-completely`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GraspNoise {
    /// The grasp slips when the object's true horizontal position is further
    /// than this from the believed one.
    pub slip_threshold_m: f64,
    /// ... or when its true yaw differs by more than this for a side grasp.
    pub yaw_threshold_rad: f64,
}

impl Default for GraspNoise {
    fn default() -> Self {
        GraspNoise {
            slip_threshold_m: 0.025,
            yaw_threshold_rad: 0.35,
        }
    }
}

/// Durations of the simulated clock (the paper's Runtime rows).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Timing {
    /// Base speed when driving.
    pub drive_speed_mps: f64,
    /// Base turning speed.
    pub turn_speed_radps: f64,
    /// Torso speed.
    pub torso_speed_mps: f64,
    /// Time per key pose of an arm motion.
    pub arm_key_pose_s: f64,
    /// Opening or closing the gripper.
    pub gripper_s: f64,
    /// One perception call.
    pub perception_s: f64,
    /// Pointing the head.
    pub head_s: f64,
}

impl Default for Timing {
    fn default() -> Self {
        Timing {
            drive_speed_mps: 0.3,
            turn_speed_radps: 0.5,
            torso_speed_mps: 0.013,
            arm_key_pose_s: 2.0,
            gripper_s: 1.0,
            perception_s: 1.5,
            head_s: 0.5,
        }
    }
}

impl NoiseModel {
    /// Checks that every sigma and threshold is in [0, [`MAX_NOISE`]], the
    /// reference distance in (0, [`MAX_NOISE`]] and every probability in
    /// [0, 1]; the message names the offending key.
    pub fn validate(&self) -> Result<(), String> {
        let p = &self.perception;
        let d = p.reference_distance_m;
        if !(d.is_finite() && d > 0.0 && d <= MAX_NOISE) {
            return Err(format!(
                "noise.perception.reference_distance_m = {d:?}: must be a number > 0 and <= {MAX_NOISE}"
            ));
        }
        let nonneg = [
            ("perception.position_sigma_m", p.position_sigma_m),
            ("perception.min_position_sigma_m", p.min_position_sigma_m),
            ("perception.yaw_sigma_rad", p.yaw_sigma_rad),
            ("base.position_sigma_m", self.base.position_sigma_m),
            ("base.yaw_sigma_rad", self.base.yaw_sigma_rad),
            ("grasp.slip_threshold_m", self.grasp.slip_threshold_m),
            ("grasp.yaw_threshold_rad", self.grasp.yaw_threshold_rad),
        ];
        for (key, v) in nonneg {
            if !(v.is_finite() && (0.0..=MAX_NOISE).contains(&v)) {
                return Err(format!(
                    "noise.{key} = {v:?}: must be a number >= 0 and <= {MAX_NOISE}"
                ));
            }
        }
        for (key, v) in [
            ("perception.axis_flip_probability", p.axis_flip_probability),
            ("perception.miss_probability", p.miss_probability),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(format!(
                    "noise.{key} = {v}: a probability must be in [0, 1]"
                ));
            }
        }
        Ok(())
    }
}

/// The largest sigma or threshold of the noise model (metres or radians):
/// larger ones put the belief, or the robot, kilometres away.
pub const MAX_NOISE: f64 = 100.0;

/// Every speed and duration of [`Timing`] is in [1/`TIMING_RANGE`,
/// `TIMING_RANGE`] (SI units), so that no simulated duration overflows.
pub const TIMING_RANGE: f64 = 1e6;

impl Timing {
    /// Checks that every duration and speed is in [1/[`TIMING_RANGE`],
    /// [`TIMING_RANGE`]].
    pub fn validate(&self) -> Result<(), String> {
        let all = [
            ("drive_speed_mps", self.drive_speed_mps),
            ("turn_speed_radps", self.turn_speed_radps),
            ("torso_speed_mps", self.torso_speed_mps),
            ("arm_key_pose_s", self.arm_key_pose_s),
            ("gripper_s", self.gripper_s),
            ("perception_s", self.perception_s),
            ("head_s", self.head_s),
        ];
        for (key, v) in all {
            if !(v.is_finite() && (1.0 / TIMING_RANGE..=TIMING_RANGE).contains(&v)) {
                return Err(format!(
                    "timing.{key} = {v:?}: must be a number in [{:?}, {TIMING_RANGE:?}]",
                    1.0 / TIMING_RANGE
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_valid() {
        NoiseModel::default().validate().unwrap();
        Timing::default().validate().unwrap();
    }

    #[test]
    fn huge_or_tiny_numbers_are_refused() {
        // Each of these once made a scenario run panic: a simulated duration
        // beyond what `Duration` holds.
        let t = Timing {
            drive_speed_mps: 1e-300,
            ..Timing::default()
        };
        assert!(t.validate().unwrap_err().contains("timing.drive_speed_mps"));
        let t = Timing {
            arm_key_pose_s: 1e300,
            ..Timing::default()
        };
        assert!(
            t.validate()
                .unwrap_err()
                .contains("timing.arm_key_pose_s = 1e300")
        );
        let n = NoiseModel {
            base: BaseNoise {
                position_sigma_m: 1e300,
                ..BaseNoise::default()
            },
            ..NoiseModel::default()
        };
        let e = n.validate().unwrap_err();
        assert!(e.contains("noise.base.position_sigma_m = 1e300"), "{e}");
        let n = NoiseModel {
            perception: PerceptionNoise {
                reference_distance_m: 0.0,
                ..PerceptionNoise::default()
            },
            ..NoiseModel::default()
        };
        let e = n.validate().unwrap_err();
        assert!(e.contains("noise.perception.reference_distance_m"), "{e}");
    }
}

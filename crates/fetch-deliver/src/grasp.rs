//! Grasp types and the key poses of reaching, lifting and placing: the
//! `grasp_type`, `reaching_trajectory` and `lifting_trajectory` knowledge
//! preconditions of the paper's fetch plan, as pure functions of poses.
//!
//! Tool frame convention (the ROS convention of `*_gripper_tool_frame`):
//! x points from the palm along the fingers (the approach direction), the
//! fingers close along y, z is the palm's "up". A grasp is the tool's pose in
//! the object frame; the object frame has x at its front, z up.

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;
use std::str::FromStr;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Distance of the pre-grasp and retreat poses from the grasp, along the
/// approach direction (metres).
pub const APPROACH_DISTANCE: f64 = 0.10;

/// Height of the lift after gripping and of the pre-place pose above the target (metres).
pub const LIFT_HEIGHT: f64 = 0.10;

/// A top grasp keeps the tool frame at least this high above the object's
/// bottom, so the fingertips clear the surface it stands on (metres).
pub const TOP_GRASP_FLOOR_CLEARANCE: f64 = 0.02;

/// How the gripper takes an object, relative to the object's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Grasp {
    /// From the object's front (its -x side), moving along +x.
    Front,
    /// From the object's back (+x side), moving along -x.
    Back,
    /// From the object's left (+y side), moving along -y.
    Left,
    /// From the object's right (-y side), moving along +y.
    Right,
    /// From above, moving down.
    Top,
}

impl Grasp {
    /// Every grasp, in a fixed order.
    pub const ALL: [Grasp; 5] = [
        Grasp::Front,
        Grasp::Back,
        Grasp::Left,
        Grasp::Right,
        Grasp::Top,
    ];

    /// The grasp's name as designators and scene files spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            Grasp::Front => "front",
            Grasp::Back => "back",
            Grasp::Left => "left",
            Grasp::Right => "right",
            Grasp::Top => "top",
        }
    }

    /// The tool's pose in the object frame when gripping an object whose
    /// shape is `half_height` high above its centre.
    ///
    /// ```
    /// use prospect_fetch_deliver::grasp::Grasp;
    /// use nalgebra::Vector3;
    /// let g = Grasp::Top.object_to_tool(0.1);
    /// // approach (tool x) points down
    /// assert!((g.rotation * Vector3::x() - (-Vector3::z())).norm() < 1e-12);
    /// ```
    pub fn object_to_tool(self, half_height: f64) -> Isometry3<f64> {
        let yaw = |a: f64| UnitQuaternion::from_euler_angles(0.0, 0.0, a);
        match self {
            Grasp::Front => Isometry3::from_parts(Translation3::identity(), yaw(0.0)),
            Grasp::Back => Isometry3::from_parts(Translation3::identity(), yaw(PI)),
            Grasp::Left => Isometry3::from_parts(Translation3::identity(), yaw(-FRAC_PI_2)),
            Grasp::Right => Isometry3::from_parts(Translation3::identity(), yaw(FRAC_PI_2)),
            Grasp::Top => {
                // Fingertips 3 cm below the top face, but never closer than
                // TOP_GRASP_FLOOR_CLEARANCE to the object's bottom (the
                // surface it stands on): thin objects are taken at their top.
                let depth = (half_height - 0.03).max(TOP_GRASP_FLOOR_CLEARANCE - half_height);
                Isometry3::from_parts(
                    Translation3::new(0.0, 0.0, depth),
                    UnitQuaternion::from_euler_angles(0.0, FRAC_PI_2, 0.0),
                )
            }
        }
    }
}

impl Grasp {
    /// The width of an object of bounding-box `size` (x, y, z in its own
    /// frame) between the fingers for this grasp: the fingers close along the
    /// tool's y axis, which is the object's y for front, back and top grasps
    /// and its x for side grasps.
    pub fn width_across_fingers(self, size: [f64; 3]) -> f64 {
        match self {
            Grasp::Left | Grasp::Right => size[0],
            Grasp::Front | Grasp::Back | Grasp::Top => size[1],
        }
    }

    /// The `gripper_opening` knowledge precondition: the object's width
    /// across the fingers plus `clearance`, at most `max_opening`.
    pub fn gripper_opening(self, size: [f64; 3], clearance: f64, max_opening: f64) -> f64 {
        (self.width_across_fingers(size) + clearance).min(max_opening)
    }
}

impl fmt::Display for Grasp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Grasp {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Grasp::ALL
            .into_iter()
            .find(|g| g.as_str() == s)
            .ok_or_else(|| {
                format!("unknown grasp \"{s}\" (expected one of front, back, left, right, top)")
            })
    }
}

/// The key poses of a pick-up in the world frame: pre-grasp, grasp, lift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PickKeyPoses {
    /// Before the object, backed off along the approach direction.
    pub pre_grasp: Isometry3<f64>,
    /// Where the gripper closes.
    pub grasp: Isometry3<f64>,
    /// Lifted after gripping.
    pub lift: Isometry3<f64>,
}

/// The key poses of a place in the world frame: pre-place (above), place, retreat.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaceKeyPoses {
    /// Above the target.
    pub pre_place: Isometry3<f64>,
    /// Where the gripper opens.
    pub place: Isometry3<f64>,
    /// Backed off along the approach direction after opening.
    pub retreat: Isometry3<f64>,
}

fn backed_off(tool: &Isometry3<f64>) -> Isometry3<f64> {
    tool * Translation3::new(-APPROACH_DISTANCE, 0.0, 0.0)
}

fn raised(tool: &Isometry3<f64>) -> Isometry3<f64> {
    Translation3::from(Vector3::new(0.0, 0.0, LIFT_HEIGHT)) * tool
}

/// The `reaching_trajectory` and `lifting_trajectory` of a grasp: key poses of
/// the tool for an object at `object` (world frame).
pub fn pick_key_poses(object: &Isometry3<f64>, grasp: Grasp, half_height: f64) -> PickKeyPoses {
    let tool = object * grasp.object_to_tool(half_height);
    PickKeyPoses {
        pre_grasp: backed_off(&tool),
        grasp: tool,
        lift: raised(&tool),
    }
}

/// The key poses of placing an object held with `grasp` at `target` (world frame).
pub fn place_key_poses(target: &Isometry3<f64>, grasp: Grasp, half_height: f64) -> PlaceKeyPoses {
    let tool = target * grasp.object_to_tool(half_height);
    PlaceKeyPoses {
        pre_place: raised(&tool),
        place: tool,
        retreat: backed_off(&tool),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for g in Grasp::ALL {
            assert_eq!(g.as_str().parse::<Grasp>(), Ok(g));
        }
        assert!("sideways".parse::<Grasp>().is_err());
    }

    #[test]
    fn front_grasp_approaches_along_object_x() {
        let object = Isometry3::translation(1.0, 0.0, 0.9);
        let k = pick_key_poses(&object, Grasp::Front, 0.1);
        assert!((k.grasp.translation.vector - object.translation.vector).norm() < 1e-12);
        assert!((k.pre_grasp.translation.x - (1.0 - APPROACH_DISTANCE)).abs() < 1e-12);
        assert!((k.lift.translation.z - (0.9 + LIFT_HEIGHT)).abs() < 1e-12);
    }

    #[test]
    fn back_grasp_is_front_grasp_turned_around() {
        let object = Isometry3::translation(1.0, 0.0, 0.9);
        let k = pick_key_poses(&object, Grasp::Back, 0.1);
        assert!((k.pre_grasp.translation.x - (1.0 + APPROACH_DISTANCE)).abs() < 1e-12);
    }

    #[test]
    fn place_retreats_along_approach() {
        let target = Isometry3::translation(0.0, 0.0, 0.8);
        let k = place_key_poses(&target, Grasp::Left, 0.1);
        // left: approach along -y of the object, so the retreat is at +y
        assert!((k.retreat.translation.y - APPROACH_DISTANCE).abs() < 1e-12);
        assert!((k.pre_place.translation.z - (0.8 + LIFT_HEIGHT)).abs() < 1e-12);
    }
}

//! Poses as plain numbers: a position and a unit quaternion.

use serde::{Deserialize, Serialize};

/// A rigid pose: position `[x, y, z]` in metres and orientation as a
/// quaternion `[x, y, z, w]`.
///
/// Plain arrays on purpose: this crate has no linear-algebra dependency;
/// the domain converts to its own math types at the boundary. The frame the
/// pose is expressed in is a convention of the designator that holds it
/// (usually the map frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Translation `[x, y, z]`.
    pub position: [f64; 3],
    /// Rotation as a quaternion `[x, y, z, w]`.
    pub orientation: [f64; 4],
}

impl Pose {
    /// The identity pose: at the origin, not rotated.
    pub const IDENTITY: Pose = Pose {
        position: [0.0; 3],
        orientation: [0.0, 0.0, 0.0, 1.0],
    };

    /// A pose at `position` with no rotation.
    pub fn from_position(position: [f64; 3]) -> Self {
        Pose {
            position,
            ..Pose::IDENTITY
        }
    }

    /// A pose from a position and a quaternion `[x, y, z, w]`.
    pub fn new(position: [f64; 3], orientation: [f64; 4]) -> Self {
        Pose {
            position,
            orientation,
        }
    }
}

impl Default for Pose {
    fn default() -> Self {
        Pose::IDENTITY
    }
}

//! `WorldState`: the small, dynamic part of a world that a fork copies: the
//! robot's base pose and joint positions, and where each object is.

use nalgebra::Isometry3;

/// The planar pose of the robot's base (its URDF root link): position in the
/// floor plane and heading.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BasePose {
    /// Metres.
    pub x: f64,
    /// Metres.
    pub y: f64,
    /// Radians about the world z axis.
    pub yaw: f64,
}

/// An object held by the robot: it moves with a link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment {
    /// The robot link index it is attached to.
    pub link: usize,
    /// The object's pose in the link frame.
    pub relative: Isometry3<f64>,
}

/// Where an object is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectState {
    /// The object's world pose (when attached: its pose at the moment it was
    /// attached; the current one follows the link).
    pub pose: Isometry3<f64>,
    /// The link it is attached to, if any.
    pub attached: Option<Attachment>,
}

/// The dynamic state of a world: plain small vectors, cloned by a fork.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WorldState {
    /// The robot's base pose.
    pub base: BasePose,
    /// The robot's joint variables (indexed like the kinematic tree's
    /// variables; see [`crate::Robot::variable`]).
    pub q: Vec<f64>,
    /// One entry per object of the static world, in its order.
    pub objects: Vec<ObjectState>,
}

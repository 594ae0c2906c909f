//! Scalar and geometry aliases used throughout the crate, so the rest of the
//! code never spells out a concrete nalgebra type twice.

/// The scalar type of every kinematic quantity (metres, radians).
pub type Real = f64;

/// A rigid transform (rotation plus translation), e.g. the pose of a link in
/// the world or of a tool frame in a chain's root frame.
pub type Pose = nalgebra::Isometry3<Real>;

/// A 3-vector of [`Real`].
pub type Vector3 = nalgebra::Vector3<Real>;

/// A unit-length 3-vector, e.g. a joint axis.
pub type UnitVector3 = nalgebra::Unit<Vector3>;

/// A unit quaternion (rotation).
pub type Rotation = nalgebra::UnitQuaternion<Real>;

/// A translation.
pub type Translation = nalgebra::Translation3<Real>;

/// The 6×N geometric Jacobian of a [`Chain`](crate::Chain): rows 0..3 are the
/// linear velocity of the tip, rows 3..6 the angular velocity, both expressed
/// in the chain's root frame; one column per chain variable.
pub type Jacobian = nalgebra::Matrix6xX<Real>;

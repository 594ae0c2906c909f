//! Conversions between the domain's poses (nalgebra, f64) and the plain
//! poses that designators carry.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use prospect_designators::Pose;
use prospect_world::BasePose;

/// A designator pose from an isometry.
pub fn to_desig(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::new([t.x, t.y, t.z], [q.i, q.j, q.k, q.w])
}

/// An isometry from a designator pose (the quaternion is normalised).
pub fn from_desig(p: &Pose) -> Isometry3<f64> {
    let [x, y, z, w] = p.orientation;
    Isometry3::from_parts(
        Translation3::new(p.position[0], p.position[1], p.position[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)),
    )
}

/// The planar base pose a designator pose stands for (its x, y and yaw).
pub fn base_of(p: &Pose) -> BasePose {
    let iso = from_desig(p);
    let (_, _, yaw) = iso.rotation.euler_angles();
    BasePose {
        x: p.position[0],
        y: p.position[1],
        yaw,
    }
}

/// The designator pose of a planar base pose (on the floor).
pub fn base_to_desig(b: BasePose) -> Pose {
    to_desig(&Isometry3::new(
        nalgebra::Vector3::new(b.x, b.y, 0.0),
        nalgebra::Vector3::z() * b.yaw,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let iso = Isometry3::new(
            nalgebra::Vector3::new(1.0, -2.0, 0.5),
            nalgebra::Vector3::new(0.1, 0.2, 0.3),
        );
        let back = from_desig(&to_desig(&iso));
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-12);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-12);
    }

    #[test]
    fn base_round_trip() {
        let b = BasePose {
            x: 0.3,
            y: -0.4,
            yaw: 2.0,
        };
        let back = base_of(&base_to_desig(b));
        assert!(
            (back.x - b.x).abs() < 1e-12
                && (back.y - b.y).abs() < 1e-12
                && (back.yaw - b.yaw).abs() < 1e-12
        );
    }
}

//! The one place where nalgebra f64 (kinematics) meets parry's glam f32
//! (geometry).
//!
//! Kinematics run in f64 for accuracy (`prospect-ik`); parry3d 0.31 and
//! rapier3d 0.36 compute in glam f32. Every conversion between the two goes
//! through this module, so the precision boundary is in one place: poses are
//! composed in f64 and rounded to f32 only at the end.

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use parry3d::math::{Pose, Rotation, Vector};

/// An nalgebra isometry (f64) as a parry pose (f32).
#[inline]
pub fn pose_from_iso(iso: &Isometry3<f64>) -> Pose {
    let t = &iso.translation.vector;
    let q = iso.rotation.as_ref();
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32),
    )
}

/// A parry pose (f32) as an nalgebra isometry (f64).
#[inline]
pub fn iso_from_pose(pose: &Pose) -> Isometry3<f64> {
    let t = pose.translation;
    let q = pose.rotation;
    Isometry3::from_parts(
        Translation3::new(f64::from(t.x), f64::from(t.y), f64::from(t.z)),
        UnitQuaternion::new_normalize(Quaternion::new(
            f64::from(q.w),
            f64::from(q.x),
            f64::from(q.y),
            f64::from(q.z),
        )),
    )
}

/// An nalgebra vector (f64) as a glam vector (f32).
#[inline]
pub fn vec_from_na(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// An nalgebra point (f64) as a glam vector (f32).
#[inline]
pub fn vec_from_point(p: &Point3<f64>) -> Vector {
    Vector::new(p.x as f32, p.y as f32, p.z as f32)
}

/// A glam vector (f32) as an nalgebra vector (f64).
#[inline]
pub fn na_from_vec(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// Three f64 coordinates as a glam vector (f32).
#[inline]
pub fn vec_from_array(a: [f64; 3]) -> Vector {
    Vector::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

/// A pose from URDF's `xyz` and `rpy` (roll about x, then pitch about y,
/// then yaw about z, all in the fixed parent frame).
pub fn iso_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// The planar pose `(x, y, yaw)` as an isometry in the plane z = 0.
pub fn iso_from_planar(x: f64, y: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_round_trip() {
        let iso = iso_from_xyz_rpy([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
        let back = iso_from_pose(&pose_from_iso(&iso));
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-6);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-6);
        let p = Point3::new(0.3, 0.2, -0.1);
        let a = iso * p;
        let b = pose_from_iso(&iso) * vec_from_point(&p);
        assert!((na_from_vec(b) - a.coords).norm() < 1e-6);
    }
}

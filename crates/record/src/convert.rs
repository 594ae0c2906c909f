//! nalgebra poses, simulated times and colours as foxglove messages.

use foxglove::schemas::{Color, Pose, Quaternion, Timestamp, Vector3};
use nalgebra::Isometry3;

/// A foxglove pose of `iso`.
pub fn pose(iso: &Isometry3<f64>) -> Pose {
    Pose {
        position: Some(vector(&iso.translation.vector)),
        orientation: Some(quaternion(&iso.rotation)),
    }
}

/// A foxglove vector.
pub fn vector(v: &nalgebra::Vector3<f64>) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

/// A foxglove quaternion.
pub fn quaternion(q: &nalgebra::UnitQuaternion<f64>) -> Quaternion {
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

/// A foxglove timestamp of `ns` nanoseconds on the recording's timeline.
pub fn timestamp(ns: u64) -> Timestamp {
    let sec = u32::try_from(ns / 1_000_000_000).unwrap_or(u32::MAX);
    let nsec = (ns % 1_000_000_000) as u32;
    Timestamp::new(sec, nsec)
}

/// Nanoseconds of `s` simulated seconds (saturating; NaN and negative are 0).
pub fn nanos(s: f64) -> u64 {
    if s.is_finite() && s > 0.0 {
        (s * 1e9).min(u64::MAX as f64) as u64
    } else {
        0
    }
}

/// A colour from components in [0, 1].
pub fn rgba(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nanoseconds_and_timestamps() {
        assert_eq!(nanos(1.5), 1_500_000_000);
        assert_eq!(nanos(f64::NAN), 0);
        assert_eq!(nanos(-1.0), 0);
        assert_eq!(timestamp(2_000_000_007), Timestamp::new(2, 7));
    }

    #[test]
    fn poses_keep_translation_and_rotation() {
        let iso = Isometry3::new(
            nalgebra::Vector3::new(1.0, 2.0, 3.0),
            nalgebra::Vector3::z() * std::f64::consts::FRAC_PI_2,
        );
        let p = pose(&iso);
        let q = p.orientation.unwrap_or_default();
        assert!((q.z - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        assert_eq!(p.position.map(|v| v.y), Some(2.0));
    }
}

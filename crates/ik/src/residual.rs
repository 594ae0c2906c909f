//! The pose residual that IK drives to zero: the position difference and
//! the rotation difference as a log-map (axis × angle) vector, both in the
//! chain's root frame.

use crate::frame::{Frame, cross};
use crate::math::{Pose, Real};

/// The residual of `current` with respect to `target`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Residual {
    /// `[p_target − p; log(R_target · Rᵀ)]`: the twist that moves `current`
    /// onto `target` to first order.
    pub(crate) e: [Real; 6],
    /// ‖p_target − p‖² (square metres).
    pub(crate) position2: Real,
    /// The squared rotation angle between the two orientations (rad²).
    pub(crate) orientation2: Real,
}

impl Residual {
    /// `‖e‖²`, the quantity the solver ranks configurations by.
    #[inline]
    pub(crate) fn norm2(&self) -> Real {
        self.position2 + self.orientation2
    }

    /// ‖p_target − p‖ (metres).
    pub(crate) fn position(&self) -> Real {
        self.position2.sqrt()
    }

    /// The rotation angle between the two orientations (radians, in [0, π]).
    pub(crate) fn orientation(&self) -> Real {
        self.orientation2.sqrt()
    }
}

/// The residual of `current` with respect to `target`.
///
/// With `rₖ`, `tₖ` the columns of the current and target rotations,
/// `R_target·Rᵀ = Σ tₖ rₖᵀ`, so its trace is `Σ rₖ·tₖ` and the vector of its
/// antisymmetric part (`sin θ · axis`) is `½ Σ rₖ × tₖ`. Small angles, the
/// common case near convergence, need neither a square root nor `atan2`.
#[inline(always)]
pub(crate) fn residual<const F: bool>(target: &Frame, current: &Frame) -> Residual {
    let (r, t) = (&current.r, &target.r);
    let mut v = [0.0; 3];
    let mut trace = 0.0;
    for k in 0..3 {
        let c = cross::<F>(&r[k], &t[k]);
        v[0] += 0.5 * c[0];
        v[1] += 0.5 * c[1];
        v[2] += 0.5 * c[2];
        trace += r[k][0] * t[k][0] + r[k][1] * t[k][1] + r[k][2] * t[k][2];
    }
    let cos = 0.5 * (trace - 1.0);
    let sin2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let (angle2, w) = if cos > 0.0 && sin2 < 1e-4 {
        // θ / sin θ = asin(s) / s by its series in s² (error < 1e-17 for s < 0.01).
        let scale = 1.0 + sin2 * (1.0 / 6.0 + sin2 * (3.0 / 40.0 + sin2 * (5.0 / 112.0)));
        (
            sin2 * scale * scale,
            [v[0] * scale, v[1] * scale, v[2] * scale],
        )
    } else if sin2 > 1e-12 {
        let sin = sin2.sqrt();
        let angle = sin.atan2(cos);
        let scale = angle / sin;
        (angle * angle, [v[0] * scale, v[1] * scale, v[2] * scale])
    } else {
        // θ ≈ π: the axis is the dominant column of (R_err + I) / 2 ≈ k kᵀ.
        let (angle, w) = half_turn(target, current);
        (angle * angle, w)
    };
    let dp = [
        target.t[0] - current.t[0],
        target.t[1] - current.t[1],
        target.t[2] - current.t[2],
    ];
    Residual {
        e: [dp[0], dp[1], dp[2], w[0], w[1], w[2]],
        position2: dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2],
        orientation2: angle2,
    }
}

/// The rotation vector of a rotation by (nearly) π.
#[cold]
fn half_turn(target: &Frame, current: &Frame) -> (Real, [Real; 3]) {
    // m[i][j] = (R_target · Rᵀ)_ij = Σ_k t_k[i] r_k[j]
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| target.r[k][i] * current.r[k][j]).sum();
        }
    }
    let i = (0..3)
        .max_by(|&a, &b| m[a][a].total_cmp(&m[b][b]))
        .unwrap_or(0);
    let col = [
        0.5 * (m[0][i] + if i == 0 { 1.0 } else { 0.0 }),
        0.5 * (m[1][i] + if i == 1 { 1.0 } else { 0.0 }),
        0.5 * (m[2][i] + if i == 2 { 1.0 } else { 0.0 }),
    ];
    let n = (col[0] * col[0] + col[1] * col[1] + col[2] * col[2]).sqrt();
    let angle = std::f64::consts::PI;
    if n > 0.0 && n.is_finite() {
        let s = angle / n;
        (angle, [col[0] * s, col[1] * s, col[2] * s])
    } else {
        (angle, [angle, 0.0, 0.0])
    }
}

/// `(position error, orientation error)` between two poses: the distance of
/// their origins (metres) and the angle of the rotation between them
/// (radians, in [0, π]). The measure of IK success.
///
/// ```
/// use prospect_ik::{pose_error, Pose};
/// use nalgebra::Vector3;
/// let a = Pose::translation(1.0, 0.0, 0.0);
/// let b = Pose::new(Vector3::new(1.0, 0.0, 0.001), Vector3::new(0.0, 0.0, 0.002));
/// let (p, o) = pose_error(&a, &b);
/// assert!((p - 0.001).abs() < 1e-15 && (o - 0.002).abs() < 1e-15);
/// ```
pub fn pose_error(a: &Pose, b: &Pose) -> (Real, Real) {
    let r = residual::<false>(&Frame::from_pose(a), &Frame::from_pose(b));
    (r.position(), r.orientation())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Rotation, Vector3};

    #[test]
    fn log_map_matches_nalgebra_over_all_angles() {
        let axis = Vector3::new(0.3, -0.4, 0.5).normalize();
        for i in 0..=2000 {
            let angle = std::f64::consts::PI * i as f64 / 2000.0;
            let base = Pose::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.4, 0.5, -0.6));
            let rel = Rotation::from_scaled_axis(axis * angle);
            let target = Pose::from_parts(base.translation, rel * base.rotation);
            let r = residual::<false>(&Frame::from_pose(&target), &Frame::from_pose(&base));
            assert!(
                (r.orientation() - angle).abs() < 1e-12,
                "{angle}: {}",
                r.orientation()
            );
            let w = Vector3::new(r.e[3], r.e[4], r.e[5]);
            let expected = axis * angle;
            // Near π the sign of the axis is arbitrary.
            let err = if angle < std::f64::consts::PI - 1e-3 {
                (w - expected).norm()
            } else {
                (w - expected).norm().min((w + expected).norm())
            };
            assert!(err < 1e-9, "{angle}: {w:?} vs {expected:?}");
        }
    }
}

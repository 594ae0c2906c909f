//! `Frame`: the internal rigid transform of the hot paths, a rotation matrix
//! and a translation as plain arrays.
//!
//! Chaining joint transforms as 3×3 matrices is cheaper than as quaternions
//! (an axis-aligned joint rotation touches two columns only) and gives the
//! joint axes of the Jacobian for free (a column of the rotation). Public
//! results are converted to [`Pose`] once, at the end.
//!
//! Columns and the translation are [`Lanes`] of four numbers, the fourth
//! always zero: one AVX2 vector each, so that combining two columns is two
//! vector instructions instead of six scalar ones.

use crate::cpu::madd;
use crate::math::{Pose, Real, Rotation, Translation};
use nalgebra::Quaternion;

/// A 3-vector padded to four lanes (the fourth is zero).
pub(crate) type Lanes = [Real; 4];

/// A rigid transform: `x ↦ R·x + t`, with `R` stored column by column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    /// Columns of the rotation matrix.
    pub(crate) r: [Lanes; 3],
    /// Translation.
    pub(crate) t: Lanes,
}

impl Frame {
    /// The identity transform.
    pub(crate) const IDENTITY: Frame = Frame {
        r: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ],
        t: [0.0; 4],
    };

    /// The frame of a pose.
    pub(crate) fn from_pose(pose: &Pose) -> Frame {
        let m = pose.rotation.to_rotation_matrix();
        let m = m.matrix();
        let v = &pose.translation.vector;
        Frame {
            r: [
                [m[(0, 0)], m[(1, 0)], m[(2, 0)], 0.0],
                [m[(0, 1)], m[(1, 1)], m[(2, 1)], 0.0],
                [m[(0, 2)], m[(1, 2)], m[(2, 2)], 0.0],
            ],
            t: [v.x, v.y, v.z, 0.0],
        }
    }

    /// The pose of this frame (the rotation is converted to a quaternion
    /// with `w ≥ 0`).
    #[inline]
    pub(crate) fn to_pose(self) -> Pose {
        Pose::from_parts(
            Translation::new(self.t[0], self.t[1], self.t[2]),
            Rotation::new_unchecked(self.quaternion()),
        )
    }

    /// The unit quaternion of the rotation, `w ≥ 0`, without branches.
    ///
    /// Shepperd's method: of `4w², 4x², 4y², 4z²` (from the diagonal) the
    /// largest gives its component by a square root, accurately, and the
    /// other three follow from the off-diagonal sums and differences divided
    /// by it. The four cases are a table indexed by the largest, not
    /// branches: with random configurations any of them comes up, and a
    /// mispredicted branch costs more than the whole table.
    #[inline(always)]
    pub(crate) fn quaternion(&self) -> Quaternion<Real> {
        let r = &self.r; // m(i, j) = r[j][i]
        let (m00, m11, m22) = (r[0][0], r[1][1], r[2][2]);
        let t = [
            1.0 + m00 + m11 + m22,
            1.0 + m00 - m11 - m22,
            1.0 - m00 + m11 - m22,
            1.0 - m00 - m11 + m22,
        ];
        let a = r[1][2] - r[2][1];
        let b = r[2][0] - r[0][2];
        let c = r[0][1] - r[1][0];
        let d = r[1][0] + r[0][1];
        let e = r[2][0] + r[0][2];
        let f = r[2][1] + r[1][2];
        let table = [
            [t[0], a, b, c],
            [a, t[1], d, e],
            [b, d, t[2], f],
            [c, e, f, t[3]],
        ];
        let k01 = usize::from(t[1] > t[0]);
        let k23 = 2 + usize::from(t[3] > t[2]);
        let k = if t[k23] > t[k01] { k23 } else { k01 };
        let row = table[k];
        // 0.5 / sqrt(t_k), signed so that w comes out non-negative.
        let s = (0.5 / t[k].sqrt()).copysign(row[0]);
        Quaternion::new(row[0] * s, row[1] * s, row[2] * s, row[3] * s)
    }

    /// Whether the rotation is exactly the identity.
    pub(crate) fn has_identity_rotation(&self) -> bool {
        self.r == Frame::IDENTITY.r
    }

    /// `R·v`.
    #[inline(always)]
    pub(crate) fn rotate<const F: bool>(&self, v: &[Real; 3]) -> Lanes {
        let r = &self.r;
        lanes(|i| madd::<F>(r[0][i], v[0], madd::<F>(r[1][i], v[1], r[2][i] * v[2])))
    }

    /// `self ∘ other`: first `other`, then `self`.
    #[inline(always)]
    pub(crate) fn compose<const F: bool>(&self, other: &Frame) -> Frame {
        let rt = self.rotate::<F>(&xyz(&other.t));
        Frame {
            r: [
                self.rotate::<F>(&xyz(&other.r[0])),
                self.rotate::<F>(&xyz(&other.r[1])),
                self.rotate::<F>(&xyz(&other.r[2])),
            ],
            t: lanes(|i| self.t[i] + rt[i]),
        }
    }

    /// Moves the origin by `R·v` (a translation in the local frame).
    #[inline(always)]
    pub(crate) fn translate_local<const F: bool>(&mut self, v: &[Real; 3]) {
        let rv = self.rotate::<F>(v);
        self.t = lanes(|i| self.t[i] + rv[i]);
    }
}

/// `[f(0), f(1), f(2), f(3)]`, a loop the compiler turns into one vector
/// operation.
#[inline(always)]
pub(crate) fn lanes(f: impl Fn(usize) -> Real) -> Lanes {
    let mut out = [0.0; 4];
    for (i, o) in out.iter_mut().enumerate() {
        *o = f(i);
    }
    out
}

/// The first three lanes.
#[inline(always)]
pub(crate) fn xyz(v: &Lanes) -> [Real; 3] {
    [v[0], v[1], v[2]]
}

/// A constant transform applied on the hot path, specialised for the
/// common cases of robot descriptions (no rotation, a translation along one
/// axis): `f ← f · place`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Place {
    /// The identity.
    Identity,
    /// A translation by `d` along x.
    AlongX(Real),
    /// A translation by `d` along y.
    AlongY(Real),
    /// A translation by `d` along z.
    AlongZ(Real),
    /// A translation.
    Translate([Real; 3]),
    /// A general rigid transform.
    Full(Frame),
}

impl Place {
    /// The cheapest representation of `frame`.
    pub(crate) fn of(frame: &Frame) -> Place {
        if !frame.has_identity_rotation() {
            return Place::Full(*frame);
        }
        match xyz(&frame.t) {
            [0.0, 0.0, 0.0] => Place::Identity,
            [d, 0.0, 0.0] => Place::AlongX(d),
            [0.0, d, 0.0] => Place::AlongY(d),
            [0.0, 0.0, d] => Place::AlongZ(d),
            t => Place::Translate(t),
        }
    }

    /// `f ← f · self`.
    #[inline(always)]
    pub(crate) fn apply<const F: bool>(&self, f: &mut Frame) {
        match self {
            Place::Identity => {}
            Place::AlongX(d) => f.t = add_scaled::<F>(&f.t, *d, &f.r[0]),
            Place::AlongY(d) => f.t = add_scaled::<F>(&f.t, *d, &f.r[1]),
            Place::AlongZ(d) => f.t = add_scaled::<F>(&f.t, *d, &f.r[2]),
            Place::Translate(t) => f.translate_local::<F>(t),
            Place::Full(m) => *f = f.compose::<F>(m),
        }
    }
}

/// `t + d·c`.
#[inline(always)]
fn add_scaled<const F: bool>(t: &Lanes, d: Real, c: &Lanes) -> Lanes {
    lanes(|i| madd::<F>(d, c[i], t[i]))
}

/// `a·x + b·y`.
#[inline(always)]
pub(crate) fn lin2<const F: bool>(a: Real, x: &Lanes, b: Real, y: &Lanes) -> Lanes {
    lanes(|i| madd::<F>(a, x[i], b * y[i]))
}

/// `a × b` (the fourth lane stays zero).
#[inline(always)]
pub(crate) fn cross<const F: bool>(a: &Lanes, b: &Lanes) -> Lanes {
    // Lane i: a[i+1]·b[i+2] − a[i+2]·b[i+1] (indices mod 3), as shuffles.
    let a1 = [a[1], a[2], a[0], 0.0];
    let a2 = [a[2], a[0], a[1], 0.0];
    let b1 = [b[1], b[2], b[0], 0.0];
    let b2 = [b[2], b[0], b[1], 0.0];
    lanes(|i| madd::<F>(a1[i], b2[i], -(a2[i] * b1[i])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector3;

    #[test]
    fn pose_round_trip_and_composition() {
        let a = Pose::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.4, -1.1, 2.0));
        let b = Pose::new(Vector3::new(-0.5, 0.7, 0.05), Vector3::new(-2.5, 0.3, 0.9));
        let fa = Frame::from_pose(&a);
        let back = fa.to_pose();
        assert!((back.to_homogeneous() - a.to_homogeneous()).abs().max() < 1e-15);
        let ab = fa.compose::<false>(&Frame::from_pose(&b)).to_pose();
        assert!((ab.to_homogeneous() - (a * b).to_homogeneous()).abs().max() < 1e-15);
    }

    #[test]
    fn quaternions_of_every_case_match_nalgebra() {
        use crate::math::Rotation;
        // Near the identity (w largest) and half turns about each axis (x,
        // y, z largest), plus scattered rotations.
        let mut rotations: Vec<Rotation> = vec![
            Rotation::identity(),
            Rotation::from_euler_angles(3.1, 0.01, -0.02),
            Rotation::from_euler_angles(0.02, 3.1, 0.01),
            Rotation::from_euler_angles(-0.01, 0.02, 3.1),
            Rotation::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
        ];
        for i in 0..200 {
            let x = i as f64;
            rotations.push(Rotation::from_euler_angles(x * 0.37, x * -1.13, x * 2.71));
        }
        for rot in rotations {
            let pose = Pose::from_parts(Translation::new(0.1, 0.2, 0.3), rot);
            let q = Frame::from_pose(&pose).quaternion();
            assert!(q.w >= 0.0);
            let expected = if rot.w < 0.0 {
                -rot.into_inner()
            } else {
                rot.into_inner()
            };
            assert!((q - expected).norm() < 1e-15, "{rot:?}: {q:?}");
        }
    }
}

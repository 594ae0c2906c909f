//! Joints: what a robot description says about one joint ([`JointSpec`]),
//! and the internal, precompiled form of its motion.

use crate::error::IkError;
use crate::frame::{Frame, Lanes, lin2};
use crate::math::{Pose, Real, UnitVector3};

/// How a joint moves its child link relative to its parent link.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the axis, within limits (radians).
    Revolute,
    /// Rotation about the axis without limits (radians).
    Continuous,
    /// Translation along the axis, within limits (metres).
    Prismatic,
    /// No motion: the child is rigidly attached to the parent.
    Fixed,
}

impl JointKind {
    /// Whether the joint contributes a variable (everything but `Fixed`).
    pub fn is_movable(self) -> bool {
        !matches!(self, JointKind::Fixed)
    }
}

/// Position limits of a joint variable, `lower ≤ q ≤ upper`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Smallest allowed value (radians or metres).
    pub lower: Real,
    /// Largest allowed value (radians or metres).
    pub upper: Real,
}

impl JointLimits {
    /// Whether `q` lies within the limits (inclusive).
    pub fn contains(&self, q: Real) -> bool {
        self.lower <= q && q <= self.upper
    }

    /// `q` clamped into the limits.
    pub fn clamp(&self, q: Real) -> Real {
        q.max(self.lower).min(self.upper)
    }

    /// The middle of the range.
    pub fn mid(&self) -> Real {
        0.5 * (self.lower + self.upper)
    }
}

/// A joint that follows another one: `q = multiplier · q_master + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct MimicSpec {
    /// Name of the master joint (a movable joint of the same tree; it may
    /// itself be a mimic joint, as long as there is no cycle).
    pub master: String,
    /// Factor applied to the master's value.
    pub multiplier: Real,
    /// Offset added after scaling (radians or metres).
    pub offset: Real,
}

/// One joint as a robot description states it: the transform from the
/// parent link's frame to the joint frame (`origin`), the axis in the joint
/// frame, and for movable joints the limits and an optional mimic rule.
///
/// The child link's pose is `parent · origin · motion(q)`, as in URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Unique joint name.
    pub name: String,
    /// How the joint moves.
    pub kind: JointKind,
    /// Parent link frame → joint frame at `q = 0`.
    pub origin: Pose,
    /// Rotation or translation axis in the joint frame (ignored for fixed
    /// joints).
    pub axis: UnitVector3,
    /// Position limits; required in spirit for revolute and prismatic joints
    /// (without them the variable is unbounded), ignored for continuous,
    /// fixed and mimic joints.
    pub limits: Option<JointLimits>,
    /// Follow another joint instead of being an independent variable.
    pub mimic: Option<MimicSpec>,
}

impl JointSpec {
    /// A fixed joint with the given origin.
    pub fn fixed(name: impl Into<String>, origin: Pose) -> JointSpec {
        JointSpec {
            name: name.into(),
            kind: JointKind::Fixed,
            origin,
            axis: UnitVector3::new_unchecked(crate::math::Vector3::x()),
            limits: None,
            mimic: None,
        }
    }

    /// A movable joint (`Revolute`, `Continuous` or `Prismatic`) without mimic.
    pub fn movable(
        name: impl Into<String>,
        kind: JointKind,
        origin: Pose,
        axis: UnitVector3,
        limits: Option<JointLimits>,
    ) -> JointSpec {
        JointSpec {
            name: name.into(),
            kind,
            origin,
            axis,
            limits,
            mimic: None,
        }
    }

    /// Checks the numbers of this joint on their own (finite origin, axis,
    /// limits and mimic factors; `lower ≤ upper`).
    pub(crate) fn validate(&self) -> Result<(), IkError> {
        let o = &self.origin;
        let origin_ok = o.translation.vector.iter().all(|x| x.is_finite())
            && o.rotation.coords.iter().all(|x| x.is_finite());
        if !origin_ok {
            return Err(IkError::NonFinite {
                what: format!("origin of joint {}", self.name),
            });
        }
        if self.kind.is_movable() && !self.axis.iter().all(|x| x.is_finite()) {
            return Err(IkError::NonFinite {
                what: format!("axis of joint {}", self.name),
            });
        }
        if let (Some(lim), JointKind::Revolute | JointKind::Prismatic, None) =
            (&self.limits, self.kind, &self.mimic)
        {
            if lim.lower.is_nan() || lim.upper.is_nan() {
                return Err(IkError::NonFinite {
                    what: format!("limits of joint {}", self.name),
                });
            }
            if lim.lower > lim.upper {
                return Err(IkError::InvalidLimits {
                    joint: self.name.clone(),
                    lower: lim.lower,
                    upper: lim.upper,
                });
            }
        }
        if let Some(m) = &self.mimic
            && !(m.multiplier.is_finite() && m.offset.is_finite())
        {
            return Err(IkError::NonFinite {
                what: format!("mimic factors of joint {}", self.name),
            });
        }
        Ok(())
    }

    /// The limits that constrain this joint's variable, if any.
    pub(crate) fn effective_limits(&self) -> Option<JointLimits> {
        match self.kind {
            JointKind::Revolute | JointKind::Prismatic => self
                .limits
                .filter(|l| l.lower.is_finite() || l.upper.is_finite()),
            JointKind::Continuous | JointKind::Fixed => None,
        }
    }
}

/// The motion of a movable joint, specialised for axis-aligned axes. A
/// negative axis is folded into the sign of the joint's scale factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Motion {
    /// Rotation about +x.
    RotX,
    /// Rotation about +y.
    RotY,
    /// Rotation about +z.
    RotZ,
    /// Rotation about a general unit axis.
    Rot([Real; 3]),
    /// Translation along a unit axis.
    Trans([Real; 3]),
}

impl Motion {
    /// The compiled motion of a movable joint and the sign to fold into its
    /// scale (−1 for an axis along −x, −y or −z).
    pub(crate) fn compile(kind: JointKind, axis: &UnitVector3) -> (Motion, Real) {
        let a = [axis.x, axis.y, axis.z];
        if kind == JointKind::Prismatic {
            return (Motion::Trans(a), 1.0);
        }
        match a {
            [x, 0.0, 0.0] if x.abs() == 1.0 => (Motion::RotX, x),
            [0.0, y, 0.0] if y.abs() == 1.0 => (Motion::RotY, y),
            [0.0, 0.0, z] if z.abs() == 1.0 => (Motion::RotZ, z),
            _ => (Motion::Rot(a), 1.0),
        }
    }

    /// Whether the motion is a rotation.
    pub(crate) fn is_rotation(&self) -> bool {
        !matches!(self, Motion::Trans(_))
    }

    /// The joint axis in the frame `f` is attached to.
    #[inline(always)]
    pub(crate) fn axis_in<const F: bool>(&self, f: &Frame) -> Lanes {
        match self {
            Motion::RotX => f.r[0],
            Motion::RotY => f.r[1],
            Motion::RotZ => f.r[2],
            Motion::Rot(a) | Motion::Trans(a) => f.rotate::<F>(a),
        }
    }

    /// `f ← f · motion(value)` for a frame `f` whose rotation is the
    /// identity (a chain's first joint), with `(s, c) = sin_cos(value)`
    /// given: the rotation is written directly.
    #[inline(always)]
    pub(crate) fn apply_to_unrotated<const F: bool>(
        &self,
        f: &mut Frame,
        value: Real,
        s: Real,
        c: Real,
    ) {
        match self {
            Motion::RotX => f.r = [[1.0, 0.0, 0.0, 0.0], [0.0, c, s, 0.0], [0.0, -s, c, 0.0]],
            Motion::RotY => f.r = [[c, 0.0, -s, 0.0], [0.0, 1.0, 0.0, 0.0], [s, 0.0, c, 0.0]],
            Motion::RotZ => f.r = [[c, s, 0.0, 0.0], [-s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
            Motion::Rot(_) | Motion::Trans(_) => self.apply_sc::<F>(f, value, s, c),
        }
    }

    /// `f ← f · motion(value)` (the hot loops use [`Motion::apply_sc`] with
    /// sines computed ahead).
    #[cfg(test)]
    pub(crate) fn apply<const F: bool>(&self, f: &mut Frame, value: Real) {
        let (s, c) = if self.is_rotation() {
            crate::sincos::sin_cos::<F>(value)
        } else {
            (0.0, 1.0)
        };
        self.apply_sc::<F>(f, value, s, c);
    }

    /// `f ← f · motion(value)` with `(s, c) = sin_cos(value)` given (unused
    /// by translations).
    #[inline(always)]
    pub(crate) fn apply_sc<const F: bool>(&self, f: &mut Frame, value: Real, s: Real, c: Real) {
        match self {
            Motion::RotX => {
                let (c1, c2) = (f.r[1], f.r[2]);
                f.r[1] = lin2::<F>(c, &c1, s, &c2);
                f.r[2] = lin2::<F>(-s, &c1, c, &c2);
            }
            Motion::RotY => {
                let (c0, c2) = (f.r[0], f.r[2]);
                f.r[0] = lin2::<F>(c, &c0, -s, &c2);
                f.r[2] = lin2::<F>(s, &c0, c, &c2);
            }
            Motion::RotZ => {
                let (c0, c1) = (f.r[0], f.r[1]);
                f.r[0] = lin2::<F>(c, &c0, s, &c1);
                f.r[1] = lin2::<F>(-s, &c0, c, &c1);
            }
            Motion::Rot(k) => {
                let v = 1.0 - c;
                // Rodrigues: columns of c·I + s·[k]× + (1−c)·k·kᵀ.
                let m: [[Real; 3]; 3] = [
                    [
                        c + v * k[0] * k[0],
                        v * k[0] * k[1] + s * k[2],
                        v * k[0] * k[2] - s * k[1],
                    ],
                    [
                        v * k[0] * k[1] - s * k[2],
                        c + v * k[1] * k[1],
                        v * k[1] * k[2] + s * k[0],
                    ],
                    [
                        v * k[0] * k[2] + s * k[1],
                        v * k[1] * k[2] - s * k[0],
                        c + v * k[2] * k[2],
                    ],
                ];
                f.r = [
                    f.rotate::<F>(&m[0]),
                    f.rotate::<F>(&m[1]),
                    f.rotate::<F>(&m[2]),
                ];
            }
            Motion::Trans(a) => {
                f.translate_local::<F>(&[a[0] * value, a[1] * value, a[2] * value]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Rotation, Translation, Vector3};

    #[test]
    fn compiled_motion_matches_axis_angle() {
        let axes = [
            Vector3::x(),
            -Vector3::y(),
            Vector3::z(),
            -Vector3::x(),
            Vector3::new(0.3, -0.5, 0.8),
        ];
        let base = Frame::from_pose(&Pose::new(
            Vector3::new(0.1, 0.2, 0.3),
            Vector3::new(0.3, -0.2, 1.0),
        ));
        for axis in axes {
            let axis = UnitVector3::new_normalize(axis);
            for kind in [JointKind::Revolute, JointKind::Prismatic] {
                let (motion, sign) = Motion::compile(kind, &axis);
                let q = 0.77;
                let mut f = base;
                motion.apply::<false>(&mut f, sign * q);
                let expected = if kind == JointKind::Prismatic {
                    base.to_pose() * Translation::from(axis.into_inner() * q)
                } else {
                    base.to_pose() * Rotation::from_axis_angle(&axis, q)
                };
                let err = (f.to_pose().to_homogeneous() - expected.to_homogeneous())
                    .abs()
                    .max();
                assert!(err < 1e-14, "{axis:?} {kind:?}: {err}");
                let mut unrotated = Frame {
                    r: Frame::IDENTITY.r,
                    t: base.t,
                };
                let mut reference = unrotated;
                motion.apply::<false>(&mut reference, sign * q);
                let (s, c) = (sign * q).sin_cos();
                motion.apply_to_unrotated::<false>(&mut unrotated, sign * q, s, c);
                let d = (unrotated.to_pose().to_homogeneous()
                    - reference.to_pose().to_homogeneous())
                .abs()
                .max();
                assert!(d < 1e-14);
                let z = motion.axis_in::<false>(&base);
                let z_expected = base.to_pose().rotation * axis.into_inner() * sign;
                assert_eq!(z[3], 0.0);
                let z = Vector3::new(z[0], z[1], z[2]);
                assert!((z - z_expected).norm() < 1e-15);
            }
        }
    }
}

//! The 6×N geometric Jacobian of a [`Chain`], computed together with the
//! tip pose in one pass over the joints.

use crate::chain::Chain;
use crate::cpu::{dispatch, madd};
use crate::error::IkError;
use crate::frame::{Frame, cross};
use crate::math::{Jacobian, Pose, Real};

impl Chain {
    /// A zeroed Jacobian buffer of the right size for this chain, to be
    /// reused across calls of [`jacobian`](Self::jacobian).
    pub fn jacobian_buffer(&self) -> Jacobian {
        Jacobian::zeros(self.dof())
    }

    /// The geometric Jacobian at `q`, written into `out` (6 × [`dof`](Self::dof)):
    /// column `i` maps the rate of variable `i` to the tip's linear velocity
    /// (rows 0..3) and angular velocity (rows 3..6), both in the root frame,
    /// with the tip as reference point. Allocation-free. (The pass computes
    /// the tip frame too; [`fk_and_jacobian`](Self::fk_and_jacobian) also
    /// returns it as a pose.)
    ///
    /// ```
    /// # use prospect_ik::{JointKind, JointSpec, KinematicTree, LinkSpec, Pose};
    /// # use nalgebra::{Unit, Vector3};
    /// # let z = Unit::new_normalize(Vector3::z());
    /// # let tree = KinematicTree::new(vec![
    /// #     LinkSpec::root("base"),
    /// #     LinkSpec::child("arm", "base", JointSpec::movable("j0", JointKind::Continuous, Pose::identity(), z, None)),
    /// #     LinkSpec::child("tool", "arm", JointSpec::fixed("t", Pose::translation(1.0, 0.0, 0.0))),
    /// # ])?;
    /// let chain = tree.chain("base", "tool")?;
    /// let mut jac = chain.jacobian_buffer();
    /// chain.jacobian(&[0.0], &mut jac)?;
    /// // Turning about z at the origin moves a tip at (1, 0, 0) along +y.
    /// assert_eq!(jac.column(0).as_slice(), &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
    /// let tip = chain.fk_and_jacobian(&[0.0], &mut jac)?;
    /// assert_eq!(tip.translation.x, 1.0);
    /// # Ok::<(), prospect_ik::IkError>(())
    /// ```
    pub fn jacobian(&self, q: &[Real], out: &mut Jacobian) -> Result<(), IkError> {
        self.jacobian_frame(q, out).map(|_| ())
    }

    /// [`jacobian`](Self::jacobian), also returning the tip pose
    /// ([`fk`](Self::fk)) that the same pass computes.
    pub fn fk_and_jacobian(&self, q: &[Real], out: &mut Jacobian) -> Result<Pose, IkError> {
        self.jacobian_frame(q, out).map(Frame::to_pose)
    }

    fn jacobian_frame(&self, q: &[Real], out: &mut Jacobian) -> Result<Frame, IkError> {
        self.check_q(q)?;
        if out.ncols() != self.dof() {
            return Err(IkError::DimensionMismatch {
                what: "Jacobian columns",
                expected: self.dof(),
                actual: out.ncols(),
            });
        }
        let (cols, _) = out.as_mut_slice().as_chunks_mut::<6>();
        Ok(self.fk_jacobian(q, cols))
    }

    /// Tip frame and Jacobian columns `[vx, vy, vz, wx, wy, wz]`;
    /// `q.len() == cols.len() == dof` is the caller's duty.
    #[inline]
    pub(crate) fn fk_jacobian(&self, q: &[Real], cols: &mut [[Real; 6]]) -> Frame {
        fk_jacobian(self, q, cols)
    }
}

dispatch! {
    /// See [`fk_jacobian_body`].
    fn fk_jacobian(chain: &Chain, q: &[Real], cols: &mut [[Real; 6]]) -> Frame => fk_jacobian_body
}

/// Tip frame and Jacobian columns `[vx, vy, vz, wx, wy, wz]`.
///
/// Column `v` is `Σ s·[z × (p_tip − p); z]` over the joints driven by
/// variable `v` (rotations; `[s·z; 0]` for translations), accumulated as
/// `angular × p_tip − Σ s·z × p` so that one pass suffices.
#[inline(always)]
pub(crate) fn fk_jacobian_body<const F: bool>(
    chain: &Chain,
    q: &[Real],
    cols: &mut [[Real; 6]],
) -> Frame {
    // With one joint per variable, in order (arms), each column is written
    // once instead of zeroed and accumulated.
    let direct = chain.one_joint_per_variable;
    if !direct {
        for c in cols.iter_mut() {
            *c = [0.0; 6];
        }
    }
    if chain.joints.is_empty() {
        return chain.start;
    }
    let trig = chain.trig::<F>(q);
    let mut f = chain.start;
    for (k, j) in chain.joints.iter().enumerate() {
        let (value, sin, cos) = trig.get::<F>(k, j, q);
        let first = k == 0;
        if !first {
            j.place::<F>(&mut f);
        }
        let z = j.motion.axis_in::<F>(&f);
        let s = j.scale;
        let c = &mut cols[j.var];
        if direct {
            *c = if j.motion.is_rotation() {
                let m = cross::<F>(&z, &f.t);
                [
                    -s * m[0],
                    -s * m[1],
                    -s * m[2],
                    s * z[0],
                    s * z[1],
                    s * z[2],
                ]
            } else {
                [s * z[0], s * z[1], s * z[2], 0.0, 0.0, 0.0]
            };
        } else if j.motion.is_rotation() {
            let m = cross::<F>(&z, &f.t);
            c[0] = madd::<F>(-s, m[0], c[0]);
            c[1] = madd::<F>(-s, m[1], c[1]);
            c[2] = madd::<F>(-s, m[2], c[2]);
            c[3] = madd::<F>(s, z[0], c[3]);
            c[4] = madd::<F>(s, z[1], c[4]);
            c[5] = madd::<F>(s, z[2], c[5]);
        } else {
            c[0] = madd::<F>(s, z[0], c[0]);
            c[1] = madd::<F>(s, z[1], c[1]);
            c[2] = madd::<F>(s, z[2], c[2]);
        }
        if first {
            chain.first_motion::<F>(&mut f, value, sin, cos);
        } else {
            j.motion.apply_sc::<F>(&mut f, value, sin, cos);
        }
    }
    chain.place_tip::<F>(&mut f);
    let p = f.t;
    for c in cols.iter_mut() {
        let m = cross::<F>(&[c[3], c[4], c[5], 0.0], &p);
        c[0] += m[0];
        c[1] += m[1];
        c[2] += m[2];
    }
    f
}

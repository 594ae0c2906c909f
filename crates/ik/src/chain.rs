//! [`Chain`]: the joints from a root frame to a tip frame, the thing IK
//! solves for, with fixed joints folded into the next movable joint.

use crate::cpu::{dispatch, madd};
use crate::error::IkError;
use crate::frame::{Frame, Place};
use crate::joint::{JointLimits, JointSpec, Motion};
use crate::math::{Pose, Real, Rotation, Translation, Vector3};
use crate::sincos::{LANES, sin_cos, sin_cos_lanes};
use crate::tree::{Drive, Variable};
use nalgebra::Quaternion;

/// A movable joint of a chain, with every fixed joint before it (back to the
/// previous movable joint) folded into its origin.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ChainJoint {
    /// Previous joint frame (after its motion) → this joint's frame.
    pub(crate) origin: Frame,
    /// `origin`, specialised.
    pub(crate) place: Place,
    pub(crate) motion: Motion,
    /// Index into the chain's variables.
    pub(crate) var: usize,
    /// `value = scale · q[var] + offset` (the sign of a negative axis folded in).
    pub(crate) scale: Real,
    pub(crate) offset: Real,
}

impl ChainJoint {
    /// The joint's value at `q`.
    #[inline(always)]
    pub(crate) fn value<const F: bool>(&self, q: &[Real]) -> Real {
        madd::<F>(self.scale, q[self.var], self.offset)
    }

    /// `f ← f · origin`.
    #[inline(always)]
    pub(crate) fn place<const F: bool>(&self, f: &mut Frame) {
        self.place.apply::<F>(f);
    }
}

/// The kinematic chain from a root link to a tip frame: what IK solves for.
///
/// Immutable after construction and `Send + Sync`, so one chain serves any
/// number of threads. Chain configurations `q` are indexed by
/// [`variables`](Self::variables) (the independent variables met on the
/// path, in order from root to tip); [`tree_variables`](Self::tree_variables)
/// maps them to the tree's variables.
///
/// ```
/// use prospect_ik::{JointKind, JointSpec, KinematicTree, LinkSpec, Pose};
/// use nalgebra::{Unit, Vector3};
///
/// let z = Unit::new_normalize(Vector3::z());
/// let tree = KinematicTree::new(vec![
///     LinkSpec::root("base"),
///     LinkSpec::child("upper", "base", JointSpec::movable("j0", JointKind::Continuous, Pose::identity(), z, None)),
///     LinkSpec::child("lower", "upper", JointSpec::movable("j1", JointKind::Continuous, Pose::translation(1.0, 0.0, 0.0), z, None)),
///     LinkSpec::child("tool", "lower", JointSpec::fixed("tool_joint", Pose::translation(1.0, 0.0, 0.0))),
/// ])?;
/// let chain = tree.chain("base", "tool")?;
/// assert_eq!(chain.dof(), 2);
/// let tip = chain.fk(&[std::f64::consts::FRAC_PI_2, 0.0]);
/// assert!((tip.translation.vector - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-12);
/// assert_eq!(chain.max_reach(), 2.0);
/// # Ok::<(), prospect_ik::IkError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    root: String,
    tip: String,
    pub(crate) joints: Vec<ChainJoint>,
    /// Last movable joint frame → tip frame.
    pub(crate) tip_offset: Frame,
    tip_place: Place,
    batch: Batch,
    /// Whether joint `k` drives variable `k` for every `k` and nothing else
    /// (no mimic joints on the path), so Jacobian columns need no sums.
    pub(crate) one_joint_per_variable: bool,
    /// The first joint's origin (the tip offset for a chain without joints),
    /// where the hot loops start instead of composing it onto the identity.
    pub(crate) start: Frame,
    /// Whether `start` has an identity rotation.
    pub(crate) start_unrotated: bool,
    variables: Vec<Variable>,
    tree_variables: Vec<usize>,
    limits: Vec<Option<JointLimits>>,
    pub(crate) lower: Vec<Real>,
    pub(crate) upper: Vec<Real>,
    reach_center: Vector3,
    max_reach: Real,
    /// The wrist point, if the chain has one: see [`Chain::wrist`].
    wrist: Option<Wrist>,
}

/// A point that the last revolute joints of a chain rotate about, fixed in
/// the tip frame, and how far the joints before it can carry it from the
/// reach centre: a reach test that also uses the target's orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrist {
    /// The index of the first joint (chain variable order) of the wrist.
    pub first_joint: usize,
    /// The wrist point in the tip frame.
    pub in_tip: Vector3,
    /// An upper bound of the distance from the reach centre to the wrist
    /// point over all configurations.
    pub max_reach: Real,
}

impl Wrist {
    /// Finds the wrist of `joints` (tip offset `tip` after the last one):
    /// the earliest joint `k` such that joints `k..` are revolute and every
    /// joint after `k` sits at the origin of the one before it, so that all
    /// of them rotate about the origin of joint `k`.
    fn of(joints: &[ChainJoint], tip: &Frame, limits: &[Option<JointLimits>]) -> Option<Wrist> {
        let revolute = |j: &ChainJoint| !matches!(j.motion, Motion::Trans(_));
        let coincident = |j: &ChainJoint| j.origin.t[..3].iter().all(|x| x.abs() <= 1e-12);
        let last = joints.len().checked_sub(1)?;
        if !revolute(&joints[last]) {
            return None;
        }
        let mut first = last;
        while first > 0 && coincident(&joints[first]) && revolute(&joints[first - 1]) {
            first -= 1;
        }
        // Between joint `first` and the tip there are only rotations about
        // the wrist point and the tip offset `tip`: the point is at
        // `-Rᵀ t` in the tip frame, with `tip = (R, t)`.
        let t = Vector3::new(tip.t[0], tip.t[1], tip.t[2]);
        let r = nalgebra::Matrix3::from_fn(|row, col| tip.r[col][row]);
        let in_tip = -(r.transpose() * t);
        let mut max_reach = 0.0;
        for (i, j) in joints.iter().enumerate().take(first + 1) {
            if i > 0 {
                max_reach += Vector3::new(j.origin.t[0], j.origin.t[1], j.origin.t[2]).norm();
            }
            if i < first
                && let Motion::Trans(_) = j.motion
            {
                let l = limits.get(j.var).copied().flatten();
                let extent = l.map_or(Real::INFINITY, |l| l.lower.abs().max(l.upper.abs()));
                max_reach += (j.scale * extent).abs() + j.offset.abs();
            }
        }
        Some(Wrist {
            first_joint: first,
            in_tip,
            max_reach,
        })
    }
}

impl Chain {
    /// Builds the chain from the joints on the path root → tip, each with
    /// its drive (`None` for fixed joints).
    pub(crate) fn from_path(
        root: &str,
        tip: &str,
        path: &[(&JointSpec, Option<Drive>)],
        tree_vars: &[Variable],
    ) -> Chain {
        let mut acc = Frame::IDENTITY;
        let mut joints = Vec::new();
        let mut tree_variables: Vec<usize> = Vec::new();
        for (spec, drive) in path {
            let origin = acc.compose::<false>(&Frame::from_pose(&spec.origin));
            let Some(d) = drive else {
                acc = origin;
                continue;
            };
            let var = match tree_variables.iter().position(|&v| v == d.var) {
                Some(v) => v,
                None => {
                    tree_variables.push(d.var);
                    tree_variables.len() - 1
                }
            };
            let (motion, sign) = Motion::compile(spec.kind, &spec.axis);
            joints.push(ChainJoint {
                place: Place::of(&origin),
                origin,
                motion,
                var,
                scale: sign * d.scale,
                offset: sign * d.offset,
            });
            acc = Frame::IDENTITY;
        }
        let variables: Vec<Variable> = tree_variables
            .iter()
            .filter_map(|&v| tree_vars.get(v).cloned())
            .collect();
        let limits: Vec<Option<JointLimits>> = variables.iter().map(|v| v.limits).collect();
        let lower = limits
            .iter()
            .map(|l| l.map_or(Real::NEG_INFINITY, |l| l.lower))
            .collect();
        let upper = limits
            .iter()
            .map(|l| l.map_or(Real::INFINITY, |l| l.upper))
            .collect();

        // Reach: the first joint's origin does not move; every later joint
        // origin and the tip sit at a fixed distance from the previous joint
        // origin, plus whatever a prismatic joint adds.
        let norm = |t: &[Real; 4]| Vector3::new(t[0], t[1], t[2]).norm();
        let (reach_center, max_reach) = match joints.first() {
            None => (Vector3::new(acc.t[0], acc.t[1], acc.t[2]), 0.0),
            Some(first) => {
                let mut reach = norm(&acc.t);
                for (i, j) in joints.iter().enumerate() {
                    if i > 0 {
                        reach += norm(&j.origin.t);
                    }
                    if let Motion::Trans(_) = j.motion {
                        let l = limits.get(j.var).copied().flatten();
                        let extent = l.map_or(Real::INFINITY, |l| l.lower.abs().max(l.upper.abs()));
                        reach += (j.scale * extent).abs() + j.offset.abs();
                    }
                }
                let t = first.origin.t;
                (Vector3::new(t[0], t[1], t[2]), reach)
            }
        };
        let wrist = Wrist::of(&joints, &acc, &limits);
        let start = joints.first().map_or(acc, |j| j.origin);
        let batch = Batch::of(&joints);
        let one_joint_per_variable = joints.len() == tree_variables.len()
            && joints.iter().enumerate().all(|(k, j)| j.var == k);
        Chain {
            root: root.to_string(),
            tip: tip.to_string(),
            joints,
            tip_place: Place::of(&acc),
            batch,
            one_joint_per_variable,
            start_unrotated: start.has_identity_rotation(),
            start,
            tip_offset: acc,
            variables,
            tree_variables,
            limits,
            lower,
            upper,
            reach_center,
            max_reach,
            wrist,
        }
    }

    /// Number of variables (the length of `q`).
    pub fn dof(&self) -> usize {
        self.variables.len()
    }

    /// Name of the chain's root link.
    pub fn root_link(&self) -> &str {
        &self.root
    }

    /// Name of the chain's tip link or frame.
    pub fn tip_link(&self) -> &str {
        &self.tip
    }

    /// The chain's variables, root to tip.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The names of the joints of the chain's variables, root to tip.
    pub fn joint_names(&self) -> impl ExactSizeIterator<Item = &str> + '_ {
        self.variables.iter().map(|v| v.name.as_str())
    }

    /// The limits of each variable (`None`: continuous or unbounded).
    pub fn limits(&self) -> &[Option<JointLimits>] {
        &self.limits
    }

    /// For each chain variable, the index of the same variable in the tree's
    /// [`variables`](crate::KinematicTree::variables).
    pub fn tree_variables(&self) -> &[usize] {
        &self.tree_variables
    }

    /// Whether `q` has [`dof`](Self::dof) finite entries within the limits.
    pub fn within_limits(&self, q: &[Real]) -> bool {
        q.len() == self.dof()
            && q.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(x, (lo, hi))| x.is_finite() && *lo <= *x && *x <= *hi)
    }

    /// An upper bound of the distance from [`reach_center`](Self::reach_center)
    /// to the tip over all configurations (the sum of the link lengths;
    /// infinite with an unbounded prismatic joint).
    pub fn max_reach(&self) -> Real {
        self.max_reach
    }

    /// The point, in the root frame, that the chain's first joint rotates
    /// about; no configuration puts the tip farther than
    /// [`max_reach`](Self::max_reach) from it.
    pub fn reach_center(&self) -> Vector3 {
        self.reach_center
    }

    /// The chain's wrist point, if its last joints are revolute joints
    /// whose axes meet in one point (at least the last joint's own origin
    /// qualifies when it is revolute).
    pub fn wrist(&self) -> Option<&Wrist> {
        self.wrist.as_ref()
    }

    /// A cheap necessary condition for reachability: `false` means no
    /// configuration (even ignoring limits) puts the tip at the target's
    /// pose, so IK need not be tried. It checks the tip's position against
    /// [`max_reach`](Self::max_reach) and, if the chain has a
    /// [`wrist`](Self::wrist), where the target's orientation puts the wrist
    /// point against the wrist's reach: most unreachable grasp poses fail the
    /// second test, which the first cannot see.
    pub fn may_reach(&self, target: &Pose) -> bool {
        self.reach_excess(target) <= 0.0
    }

    /// How far (metres) `target` lies beyond the reach bounds of
    /// [`may_reach`](Self::may_reach): positive when it fails them, zero or
    /// negative when it passes.
    pub fn reach_excess(&self, target: &Pose) -> Real {
        let slack = |bound: Real| bound * (1.0 + 1e-12) + 1e-12;
        let tip = (target.translation.vector - self.reach_center).norm() - slack(self.max_reach);
        match &self.wrist {
            Some(w) => {
                let point = target.transform_point(&w.in_tip.into());
                let wrist = (point.coords - self.reach_center).norm() - slack(w.max_reach);
                tip.max(wrist)
            }
            None => tip,
        }
    }

    /// Pose of the tip in the root frame, allocation-free.
    ///
    /// `q` must have [`dof`](Self::dof) entries; with any other length the
    /// result is a pose of NaNs (use [`try_fk`](Self::try_fk) for an error
    /// instead). Non-finite entries give a non-finite pose.
    #[inline]
    pub fn fk(&self, q: &[Real]) -> Pose {
        if q.len() != self.dof() {
            return nan_pose();
        }
        self.tip_frame(q).to_pose()
    }

    /// [`fk`](Self::fk) with its input checked: an error for a `q` of the
    /// wrong length or with a non-finite entry.
    pub fn try_fk(&self, q: &[Real]) -> Result<Pose, IkError> {
        self.check_q(q)?;
        Ok(self.tip_frame(q).to_pose())
    }

    /// Checks that `q` has `dof` finite entries.
    pub(crate) fn check_q(&self, q: &[Real]) -> Result<(), IkError> {
        if q.len() != self.dof() {
            return Err(IkError::DimensionMismatch {
                what: "q",
                expected: self.dof(),
                actual: q.len(),
            });
        }
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Err(IkError::NonFinite {
                what: format!("q[{i}]"),
            });
        }
        Ok(())
    }

    /// The tip frame; `q.len() == dof` is the caller's duty.
    #[inline]
    pub(crate) fn tip_frame(&self, q: &[Real]) -> Frame {
        tip_frame(self, q)
    }

    /// `f ← f · tip_offset`.
    #[inline(always)]
    pub(crate) fn place_tip<const F: bool>(&self, f: &mut Frame) {
        self.tip_place.apply::<F>(f);
    }
}

dispatch! {
    /// The tip frame of `chain` at `q` (`q.len() == dof` is the caller's duty).
    fn tip_frame(chain: &Chain, q: &[Real]) -> Frame => tip_frame_body
}

/// See [`tip_frame`].
#[inline(always)]
pub(crate) fn tip_frame_body<const F: bool>(chain: &Chain, q: &[Real]) -> Frame {
    if chain.joints.is_empty() {
        // `start` is then the tip offset itself.
        return chain.start;
    }
    let trig = chain.trig::<F>(q);
    let mut f = chain.start;
    for (k, j) in chain.joints.iter().enumerate() {
        let (value, s, c) = trig.get::<F>(k, j, q);
        if k == 0 {
            chain.first_motion::<F>(&mut f, value, s, c);
        } else {
            j.place::<F>(&mut f);
            j.motion.apply_sc::<F>(&mut f, value, s, c);
        }
    }
    chain.place_tip::<F>(&mut f);
    f
}

impl Chain {
    /// The values, sines and cosines of the first [`Trig::BATCH`] joints at
    /// `q`, computed [`LANES`] at a time before the pass over the joints
    /// needs them (translations get a sine they do not use).
    #[inline(always)]
    pub(crate) fn trig<const F: bool>(&self, q: &[Real]) -> Trig {
        let b = &self.batch;
        let mut x = [0.0; Trig::BATCH];
        for (i, x) in x.iter_mut().enumerate() {
            // Padding lanes have scale 0 and read q[0].
            let qi = q.get(b.var[i]).copied().unwrap_or(0.0);
            *x = madd::<F>(b.scale[i], qi, b.offset[i]);
        }
        let mut s = [0.0; Trig::BATCH];
        let mut c = [0.0; Trig::BATCH];
        for n in 0..Trig::BATCH / LANES {
            let mut lane = [0.0; LANES];
            lane.copy_from_slice(&x[n * LANES..(n + 1) * LANES]);
            let (ls, lc) = sin_cos_lanes::<F>(&lane);
            s[n * LANES..(n + 1) * LANES].copy_from_slice(&ls);
            c[n * LANES..(n + 1) * LANES].copy_from_slice(&lc);
        }
        Trig { x, s, c }
    }

    /// `f ← f · motion(value)` for the first joint, `f` being [`Chain::start`].
    #[inline(always)]
    pub(crate) fn first_motion<const F: bool>(&self, f: &mut Frame, value: Real, s: Real, c: Real) {
        let Some(first) = self.joints.first() else {
            return;
        };
        if self.start_unrotated {
            first.motion.apply_to_unrotated::<F>(f, value, s, c);
        } else {
            first.motion.apply_sc::<F>(f, value, s, c);
        }
    }
}

/// The first [`Trig::BATCH`] joints of a chain as lanes: where
/// [`Chain::trig`] reads their values from.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Batch {
    var: [usize; Trig::BATCH],
    scale: [Real; Trig::BATCH],
    offset: [Real; Trig::BATCH],
}

impl Batch {
    /// The lanes of `joints` (zero scale and offset past the last joint).
    fn of(joints: &[ChainJoint]) -> Batch {
        let mut b = Batch {
            var: [0; Trig::BATCH],
            scale: [0.0; Trig::BATCH],
            offset: [0.0; Trig::BATCH],
        };
        for (i, j) in joints.iter().take(Trig::BATCH).enumerate() {
            b.var[i] = j.var;
            b.scale[i] = j.scale;
            b.offset[i] = j.offset;
        }
        b
    }
}

/// The values, sines and cosines of a chain's first joints at one `q`.
pub(crate) struct Trig {
    x: [Real; Trig::BATCH],
    s: [Real; Trig::BATCH],
    c: [Real; Trig::BATCH],
}

impl Trig {
    /// Joints computed ahead: two vectors of [`LANES`], enough for arms.
    pub(crate) const BATCH: usize = 2 * LANES;

    /// `(value, sin, cos)` of joint `k` (`joint`), computed now past
    /// [`Trig::BATCH`].
    #[inline(always)]
    pub(crate) fn get<const F: bool>(
        &self,
        k: usize,
        joint: &ChainJoint,
        q: &[Real],
    ) -> (Real, Real, Real) {
        if k < Trig::BATCH {
            return (self.x[k], self.s[k], self.c[k]);
        }
        let value = joint.value::<F>(q);
        let (s, c) = sin_cos::<F>(value);
        (value, s, c)
    }
}

/// A pose whose every number is NaN.
fn nan_pose() -> Pose {
    let n = Real::NAN;
    Pose::from_parts(
        Translation::new(n, n, n),
        Rotation::new_unchecked(Quaternion::new(n, n, n, n)),
    )
}

//! [`FkSubset`]: forward kinematics of chosen links of a [`KinematicTree`]
//! only, with the fixed joints between them collapsed into constant offsets.
//!
//! A robot's tree has many links that no query needs (sensor frames, caster
//! wheels, links without shapes) and long runs of fixed joints. A collision
//! check needs only the links that carry shapes; their poses depend only on
//! the movable joints above them. The subset computes exactly those: one
//! step per chosen link and per movable ancestor of one, each step the pose
//! of its nearest computed ancestor times a precomputed constant offset,
//! then the joint's motion. On the PR2 this is 37 steps instead of 82.

use crate::cpu::dispatch;
use crate::error::IkError;
use crate::joint::JointKind;
use crate::math::{Pose, Real, UnitVector3};
use crate::tree::{Drive, KinematicTree, apply_motion};

/// One step of an [`FkSubset`]: `out[link] = anchor · offset · motion(q)`.
#[derive(Debug, Clone, PartialEq)]
struct Step {
    link: usize,
    /// The computed ancestor this link's pose is built on; `None` for the
    /// root pose.
    anchor: Option<usize>,
    /// The fixed transforms from the anchor to this link's joint frame,
    /// multiplied out.
    offset: Pose,
    offset_is_identity: bool,
    motion: Option<(JointKind, UnitVector3, Drive)>,
}

/// Forward kinematics of a chosen set of links of a [`KinematicTree`],
/// built once by [`KinematicTree::fk_subset`] and immutable after that.
///
/// [`fk`](Self::fk) writes the world pose of each chosen link (and of each
/// movable ancestor of one) into a buffer indexed by link index, like
/// [`KinematicTree::fk_all`], and leaves every other entry as it was. The
/// poses are those of `fk_all` up to rounding (~1e-15).
///
/// ```
/// use prospect_ik::{JointKind, JointLimits, JointSpec, KinematicTree, LinkSpec, Pose};
/// use nalgebra::{Unit, Vector3};
///
/// let z = Unit::new_normalize(Vector3::z());
/// let lim = Some(JointLimits { lower: -2.0, upper: 2.0 });
/// let tree = KinematicTree::new(vec![
///     LinkSpec::root("base"),
///     LinkSpec::child("mount", "base", JointSpec::fixed("m", Pose::translation(0.0, 0.0, 0.3))),
///     LinkSpec::child("arm", "mount", JointSpec::movable("j", JointKind::Revolute, Pose::identity(), z, lim)),
///     LinkSpec::child("tool", "arm", JointSpec::fixed("t", Pose::translation(0.5, 0.0, 0.0))),
///     LinkSpec::child("sensor", "base", JointSpec::fixed("s", Pose::translation(0.1, 0.0, 0.0))),
/// ])?;
/// let tool = tree.link_index("tool").unwrap_or(0);
/// let subset = tree.fk_subset(&[tool])?;
/// assert!(subset.computes(tool) && !subset.computes(tree.link_index("sensor").unwrap_or(0)));
/// let (mut a, mut b) = (vec![Pose::identity(); tree.link_count()], vec![Pose::identity(); tree.link_count()]);
/// subset.fk(&[0.4], &Pose::identity(), &mut a)?;
/// tree.fk_all(&[0.4], &Pose::identity(), &mut b)?;
/// assert!((a[tool].translation.vector - b[tool].translation.vector).norm() < 1e-12);
/// # Ok::<(), prospect_ik::IkError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FkSubset {
    steps: Vec<Step>,
    computed: Vec<bool>,
    variable_count: usize,
}

impl KinematicTree {
    /// A forward kinematics of the links `links` (link indices) only: see
    /// [`FkSubset`].
    ///
    /// Errors: a link index out of range.
    pub fn fk_subset(&self, links: &[usize]) -> Result<FkSubset, IkError> {
        let n = self.link_count();
        let moves = |l: usize| {
            self.joints
                .get(l)
                .and_then(Option::as_ref)
                .is_some_and(|j| j.drive.is_some())
        };
        let mut computed = vec![false; n];
        for &l in links {
            if l >= n {
                return Err(IkError::UnknownLink(format!(
                    "link index {l} (the tree has {n} links)"
                )));
            }
            computed[l] = true;
            let mut a = self.parent(l);
            while let Some(x) = a {
                if moves(x) {
                    computed[x] = true;
                }
                a = self.parent(x);
            }
        }
        // Links are stored parents before children, so every anchor is
        // computed before the steps that use it.
        let mut steps = Vec::new();
        for l in 0..n {
            if !computed[l] {
                continue;
            }
            let Some(j) = self.joints.get(l).and_then(Option::as_ref) else {
                steps.push(Step {
                    link: l,
                    anchor: None,
                    offset: Pose::identity(),
                    offset_is_identity: true,
                    motion: None,
                });
                continue;
            };
            // Ancestors that are not computed are joined by motionless
            // joints: fold their origins into the offset.
            let mut offset = j.origin;
            let mut anchor = self.parent(l);
            while let Some(x) = anchor {
                if computed[x] {
                    break;
                }
                match self.joints.get(x).and_then(Option::as_ref) {
                    Some(jx) => {
                        offset = jx.origin * offset;
                        anchor = self.parent(x);
                    }
                    // The root: its pose is the root pose itself.
                    None => anchor = None,
                }
            }
            steps.push(Step {
                link: l,
                anchor,
                offset_is_identity: offset == Pose::identity(),
                offset,
                motion: j.drive.map(|d| (j.kind, j.axis, d)),
            });
        }
        Ok(FkSubset {
            steps,
            computed,
            variable_count: self.variables().len(),
        })
    }
}

impl FkSubset {
    /// Whether [`fk`](Self::fk) writes the pose of link `link` (a chosen
    /// link or a movable ancestor of one).
    pub fn computes(&self, link: usize) -> bool {
        self.computed.get(link).copied().unwrap_or(false)
    }

    /// The number of poses one [`fk`](Self::fk) computes.
    pub fn step_count(&self) -> usize {
        self.steps.len()
    }

    /// World poses of the subset's links for the tree configuration `q`,
    /// with the root link at `root`, written into `out` (indexed by link
    /// index, [`KinematicTree::link_count`] entries); other entries are left
    /// as they were. Allocation-free.
    ///
    /// Errors: `q` or `out` of the wrong length; a non-finite entry in `q`.
    pub fn fk(&self, q: &[Real], root: &Pose, out: &mut [Pose]) -> Result<(), IkError> {
        if q.len() != self.variable_count {
            return Err(IkError::DimensionMismatch {
                what: "q",
                expected: self.variable_count,
                actual: q.len(),
            });
        }
        if out.len() != self.computed.len() {
            return Err(IkError::DimensionMismatch {
                what: "out",
                expected: self.computed.len(),
                actual: out.len(),
            });
        }
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Err(IkError::NonFinite {
                what: format!("q[{i}]"),
            });
        }
        fk_subset(self, q, root, out);
        Ok(())
    }
}

dispatch! {
    /// The loop of [`FkSubset::fk`] on checked inputs.
    fn fk_subset(subset: &FkSubset, q: &[Real], root: &Pose, out: &mut [Pose]) -> () => fk_subset_body
}

#[inline(always)]
fn fk_subset_body<const F: bool>(subset: &FkSubset, q: &[Real], root: &Pose, out: &mut [Pose]) {
    for s in &subset.steps {
        let base = match s.anchor {
            Some(a) => out[a],
            None => *root,
        };
        let mut pose = if s.offset_is_identity {
            base
        } else {
            base * s.offset
        };
        if let Some((kind, axis, d)) = &s.motion {
            apply_motion::<F>(&mut pose, *kind, axis, *d, q);
        }
        out[s.link] = pose;
    }
}

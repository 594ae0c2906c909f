//! [`KinematicTree`]: every link of a robot and the joints between them,
//! forward kinematics of all links, and the extraction of [`Chain`]s.

use std::collections::HashMap;

use crate::chain::Chain;
use crate::cpu::dispatch;
use crate::error::IkError;
use crate::joint::{JointKind, JointLimits, JointSpec};
use crate::math::{Pose, Real, Rotation, UnitVector3};
use crate::sincos::sin_cos;
use nalgebra::Quaternion;

/// One link as a robot description states it: its name and, unless it is the
/// root, its parent link and the joint from the parent to it.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSpec {
    /// Unique link name.
    pub name: String,
    /// `(parent link name, joint from the parent to this link)`; `None` for
    /// the root link.
    pub parent: Option<(String, JointSpec)>,
}

impl LinkSpec {
    /// The root link.
    pub fn root(name: impl Into<String>) -> LinkSpec {
        LinkSpec {
            name: name.into(),
            parent: None,
        }
    }

    /// A link attached to `parent` by `joint`.
    pub fn child(name: impl Into<String>, parent: impl Into<String>, joint: JointSpec) -> LinkSpec {
        LinkSpec {
            name: name.into(),
            parent: Some((parent.into(), joint)),
        }
    }
}

/// An independent joint variable of a tree or chain: a revolute, continuous
/// or prismatic joint that is not a mimic joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The joint's name.
    pub name: String,
    /// The joint's kind (never `Fixed`).
    pub kind: JointKind,
    /// Position limits; `None` for continuous and unbounded joints.
    pub limits: Option<JointLimits>,
}

/// How a link's joint value is derived from the tree's variables:
/// `value = scale · q[var] + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Drive {
    /// Index into the tree's variables.
    pub(crate) var: usize,
    /// Multiplier (1 for an ordinary joint).
    pub(crate) scale: Real,
    /// Offset (0 for an ordinary joint).
    pub(crate) offset: Real,
}

/// The compiled joint of a non-root link, for [`KinematicTree::fk_all`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TreeJoint {
    pub(crate) origin: Pose,
    pub(crate) origin_is_identity: bool,
    pub(crate) kind: JointKind,
    pub(crate) axis: UnitVector3,
    pub(crate) drive: Option<Drive>,
}

/// Every link of a robot and the joints between them, immutable after
/// construction and cheap to share between threads.
///
/// Links are stored parents-before-children; [`link_names`](Self::link_names)
/// gives that order, which is also the order of the poses written by
/// [`fk_all`](Self::fk_all). Configurations `q` of the tree are indexed by
/// [`variables`](Self::variables): mimic joints follow their master and
/// fixed joints have no variable.
///
/// ```
/// use prospect_ik::{JointKind, JointLimits, JointSpec, KinematicTree, LinkSpec, Pose};
/// use nalgebra::{Vector3, Unit};
///
/// let hinge = JointSpec::movable(
///     "hinge",
///     JointKind::Revolute,
///     Pose::translation(0.0, 0.0, 0.5),
///     Unit::new_normalize(Vector3::z()),
///     Some(JointLimits { lower: -1.0, upper: 1.0 }),
/// );
/// let tree = KinematicTree::new(vec![
///     LinkSpec::child("arm", "base", hinge),
///     LinkSpec::root("base"),
/// ])?;
/// assert_eq!(tree.link_names().collect::<Vec<_>>(), ["base", "arm"]);
/// let mut poses = vec![Pose::identity(); tree.link_count()];
/// tree.fk_all(&[0.3], &Pose::identity(), &mut poses)?;
/// assert!((poses[1].translation.z - 0.5).abs() < 1e-12);
/// # Ok::<(), prospect_ik::IkError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicTree {
    names: Vec<String>,
    index: HashMap<String, usize>,
    parent: Vec<Option<usize>>,
    /// The spec of the joint into each link (`None` for the root).
    specs: Vec<Option<JointSpec>>,
    pub(crate) joints: Vec<Option<TreeJoint>>,
    joint_index: HashMap<String, usize>,
    variables: Vec<Variable>,
    variable_index: HashMap<String, usize>,
}

impl KinematicTree {
    /// Builds a tree from links given in any order.
    ///
    /// Rejects: no root or several roots, cycles, duplicate link or joint
    /// names, unknown parents, non-finite numbers, `lower > upper`, mimic
    /// joints whose master is unknown, fixed or part of a mimic cycle.
    pub fn new(links: Vec<LinkSpec>) -> Result<Self, IkError> {
        // Names and parents.
        let mut input_index: HashMap<&str, usize> = HashMap::with_capacity(links.len());
        for (i, l) in links.iter().enumerate() {
            if input_index.insert(l.name.as_str(), i).is_some() {
                return Err(IkError::DuplicateLink(l.name.clone()));
            }
        }
        let mut roots = Vec::new();
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        let mut joint_names: HashMap<&str, usize> = HashMap::new();
        for (i, l) in links.iter().enumerate() {
            match &l.parent {
                None => roots.push(i),
                Some((parent, joint)) => {
                    let Some(&p) = input_index.get(parent.as_str()) else {
                        return Err(IkError::UnknownParent {
                            link: l.name.clone(),
                            parent: parent.clone(),
                        });
                    };
                    if joint_names.insert(joint.name.as_str(), i).is_some() {
                        return Err(IkError::DuplicateJoint(joint.name.clone()));
                    }
                    joint.validate()?;
                    children[p].push(i);
                }
            }
        }
        let root = match roots.as_slice() {
            [r] => *r,
            [] => {
                return Err(IkError::NotATree {
                    reason: "no root link (every link has a parent), so the links form a cycle"
                        .into(),
                });
            }
            many => {
                let names: Vec<&str> = many.iter().map(|&i| links[i].name.as_str()).collect();
                return Err(IkError::NotATree {
                    reason: format!("several root links: {}", names.join(", ")),
                });
            }
        };
        // Parents before children (breadth first, children in input order).
        let mut order = Vec::with_capacity(links.len());
        order.push(root);
        let mut head = 0;
        while head < order.len() {
            let l = order[head];
            order.extend_from_slice(&children[l]);
            head += 1;
        }
        if order.len() != links.len() {
            let mut reached = vec![false; links.len()];
            for &l in &order {
                reached[l] = true;
            }
            let unreached: Vec<&str> = (0..links.len())
                .filter(|&i| !reached[i])
                .map(|i| links[i].name.as_str())
                .collect();
            return Err(IkError::NotATree {
                reason: format!(
                    "links in a cycle, not reachable from root `{}`: {}",
                    links[root].name,
                    unreached.join(", ")
                ),
            });
        }
        let mut new_of_input = vec![0usize; links.len()];
        for (new, &old) in order.iter().enumerate() {
            new_of_input[old] = new;
        }

        // Variables, in tree order.
        let mut variables = Vec::new();
        let mut variable_index = HashMap::new();
        for &old in &order {
            if let Some((_, j)) = &links[old].parent
                && j.kind.is_movable()
                && j.mimic.is_none()
            {
                variable_index.insert(j.name.clone(), variables.len());
                variables.push(Variable {
                    name: j.name.clone(),
                    kind: j.kind,
                    limits: j.effective_limits(),
                });
            }
        }

        // Drives (mimic chains resolved to independent variables).
        let spec_of = |input: usize| links[input].parent.as_ref().map(|(_, j)| j);
        let mut joints = Vec::with_capacity(links.len());
        let mut specs = Vec::with_capacity(links.len());
        let mut parent = Vec::with_capacity(links.len());
        for &old in &order {
            let Some((pname, j)) = &links[old].parent else {
                joints.push(None);
                specs.push(None);
                parent.push(None);
                continue;
            };
            parent.push(input_index.get(pname.as_str()).map(|&p| new_of_input[p]));
            let drive = if !j.kind.is_movable() {
                None
            } else {
                let (mut scale, mut offset) = (1.0, 0.0);
                let mut current = j;
                let mut steps = 0;
                while let Some(m) = &current.mimic {
                    let Some(&master_input) = joint_names.get(m.master.as_str()) else {
                        return Err(IkError::InvalidMimic {
                            joint: j.name.clone(),
                            master: m.master.clone(),
                            reason: "the master joint does not exist",
                        });
                    };
                    let Some(master) = spec_of(master_input) else {
                        return Err(IkError::InvalidMimic {
                            joint: j.name.clone(),
                            master: m.master.clone(),
                            reason: "the master joint does not exist",
                        });
                    };
                    if !master.kind.is_movable() {
                        return Err(IkError::InvalidMimic {
                            joint: j.name.clone(),
                            master: m.master.clone(),
                            reason: "the master joint is fixed",
                        });
                    }
                    offset += scale * m.offset;
                    scale *= m.multiplier;
                    current = master;
                    steps += 1;
                    if steps > links.len() {
                        return Err(IkError::InvalidMimic {
                            joint: j.name.clone(),
                            master: m.master.clone(),
                            reason: "mimic joints follow each other in a cycle",
                        });
                    }
                }
                let var = variable_index.get(&current.name).copied();
                var.map(|var| Drive { var, scale, offset })
            };
            joints.push(Some(TreeJoint {
                origin: j.origin,
                origin_is_identity: j.origin == Pose::identity(),
                kind: j.kind,
                axis: j.axis,
                drive,
            }));
            specs.push(Some(j.clone()));
        }

        let names: Vec<String> = order.iter().map(|&i| links[i].name.clone()).collect();
        let index = names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), i))
            .collect();
        let joint_index = specs
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.as_ref().map(|s| (s.name.clone(), i)))
            .collect();
        Ok(KinematicTree {
            names,
            index,
            parent,
            specs,
            joints,
            joint_index,
            variables,
            variable_index,
        })
    }

    /// Number of links.
    pub fn link_count(&self) -> usize {
        self.names.len()
    }

    /// Link names, parents before children; the index of a name in this
    /// sequence is its link index.
    pub fn link_names(&self) -> impl ExactSizeIterator<Item = &str> + '_ {
        self.names.iter().map(String::as_str)
    }

    /// The name of link `link`, if it exists.
    pub fn link_name(&self, link: usize) -> Option<&str> {
        self.names.get(link).map(String::as_str)
    }

    /// The index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// The root link's index (always 0).
    pub fn root(&self) -> usize {
        0
    }

    /// The parent of link `link` (`None` for the root or an unknown index).
    pub fn parent(&self, link: usize) -> Option<usize> {
        self.parent.get(link).copied().flatten()
    }

    /// The joint from link `link`'s parent to it (`None` for the root).
    pub fn joint(&self, link: usize) -> Option<&JointSpec> {
        self.specs.get(link).and_then(Option::as_ref)
    }

    /// The index of the link whose parent joint is called `joint_name`.
    pub fn link_of_joint(&self, joint_name: &str) -> Option<usize> {
        self.joint_index.get(joint_name).copied()
    }

    /// The independent joint variables; tree configurations `q` are indexed
    /// like this slice.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The index into [`variables`](Self::variables) of the joint called
    /// `joint_name` (`None` for fixed, mimic and unknown joints).
    pub fn variable_index(&self, joint_name: &str) -> Option<usize> {
        self.variable_index.get(joint_name).copied()
    }

    /// World pose of every link for the tree configuration `q`, with the
    /// root link at `root`, written into `out` (indexed by link index).
    /// Allocation-free.
    ///
    /// Errors: `q` or `out` of the wrong length; a non-finite entry in `q`.
    pub fn fk_all(&self, q: &[Real], root: &Pose, out: &mut [Pose]) -> Result<(), IkError> {
        if q.len() != self.variables.len() {
            return Err(IkError::DimensionMismatch {
                what: "q",
                expected: self.variables.len(),
                actual: q.len(),
            });
        }
        if out.len() != self.names.len() {
            return Err(IkError::DimensionMismatch {
                what: "out",
                expected: self.names.len(),
                actual: out.len(),
            });
        }
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Err(IkError::NonFinite {
                what: format!("q[{i}]"),
            });
        }
        fk_all(self, q, root, out);
        Ok(())
    }

    /// World pose of the one link `link` for the tree configuration `q`,
    /// with the root link at `root`: the product of the joints on the path
    /// from the root, without computing any other link. Allocation-free.
    /// Equal to entry `link` of [`fk_all`](Self::fk_all) up to rounding.
    ///
    /// Errors: `q` of the wrong length, a non-finite entry in `q` on the
    /// path, or `link` not a link index.
    ///
    /// ```
    /// use prospect_ik::{JointKind, JointSpec, KinematicTree, LinkSpec, Pose};
    /// use nalgebra::{Unit, Vector3};
    ///
    /// let z = Unit::new_normalize(Vector3::z());
    /// let tree = KinematicTree::new(vec![
    ///     LinkSpec::root("base"),
    ///     LinkSpec::child("arm", "base", JointSpec::movable("j", JointKind::Continuous, Pose::translation(0.0, 0.0, 0.5), z, None)),
    ///     LinkSpec::child("tool", "arm", JointSpec::fixed("t", Pose::translation(1.0, 0.0, 0.0))),
    /// ])?;
    /// let tool = tree.link_index("tool").unwrap_or(0);
    /// let pose = tree.fk_link(&[std::f64::consts::FRAC_PI_2], &Pose::identity(), tool)?;
    /// assert!((pose.translation.vector - Vector3::new(0.0, 1.0, 0.5)).norm() < 1e-12);
    /// # Ok::<(), prospect_ik::IkError>(())
    /// ```
    pub fn fk_link(&self, q: &[Real], root: &Pose, link: usize) -> Result<Pose, IkError> {
        if q.len() != self.variables.len() {
            return Err(IkError::DimensionMismatch {
                what: "q",
                expected: self.variables.len(),
                actual: q.len(),
            });
        }
        if link >= self.names.len() {
            return Err(IkError::UnknownLink(format!(
                "link index {link} (the tree has {} links)",
                self.names.len()
            )));
        }
        // From the link up to the root: `below` is the pose of `link` in the
        // frame of the link reached so far.
        let mut below = Pose::identity();
        let mut at = link;
        while let (Some(Some(j)), Some(Some(p))) = (self.joints.get(at), self.parent.get(at)) {
            let mut local = j.origin;
            if let Some(d) = j.drive {
                let x = q[d.var];
                if !x.is_finite() {
                    return Err(IkError::NonFinite {
                        what: format!("q[{}]", d.var),
                    });
                }
                apply_motion::<false>(&mut local, j.kind, &j.axis, d, q);
            }
            below = local * below;
            at = *p;
        }
        Ok(root * below)
    }

    /// The chain from link `root_link` to link `tip_link` (which may be a
    /// frame reached through fixed joints). `root_link` must be an ancestor
    /// of `tip_link` (or the same link).
    pub fn chain(&self, root_link: &str, tip_link: &str) -> Result<Chain, IkError> {
        let root = self
            .link_index(root_link)
            .ok_or_else(|| IkError::UnknownLink(root_link.to_string()))?;
        let tip = self
            .link_index(tip_link)
            .ok_or_else(|| IkError::UnknownLink(tip_link.to_string()))?;
        let mut path = Vec::new();
        let mut l = tip;
        while l != root {
            path.push(l);
            match self.parent(l) {
                Some(p) => l = p,
                None => {
                    return Err(IkError::NotAnAncestor {
                        root: root_link.to_string(),
                        tip: tip_link.to_string(),
                    });
                }
            }
        }
        path.reverse();
        let joints: Vec<(&JointSpec, Option<Drive>)> = path
            .iter()
            .filter_map(|&l| {
                let spec = self.joint(l)?;
                let drive = self.joints.get(l)?.as_ref()?.drive;
                Some((spec, drive))
            })
            .collect();
        Ok(Chain::from_path(
            root_link,
            tip_link,
            &joints,
            &self.variables,
        ))
    }
}

dispatch! {
    /// The loop of [`KinematicTree::fk_all`] on checked inputs.
    fn fk_all(tree: &KinematicTree, q: &[Real], root: &Pose, out: &mut [Pose]) -> () => fk_all_body
}

#[inline(always)]
fn fk_all_body<const F: bool>(tree: &KinematicTree, q: &[Real], root: &Pose, out: &mut [Pose]) {
    for link in 0..out.len() {
        let (Some(Some(j)), Some(Some(p))) = (tree.joints.get(link), tree.parent.get(link)) else {
            out[link] = *root;
            continue;
        };
        let mut pose = if j.origin_is_identity {
            out[*p]
        } else {
            out[*p] * j.origin
        };
        if let Some(d) = j.drive {
            apply_motion::<F>(&mut pose, j.kind, &j.axis, d, q);
        }
        out[link] = pose;
    }
}

/// Moves `pose` (the joint's frame after its origin) by the joint's motion
/// for the value its drive takes from `q`.
#[inline(always)]
pub(crate) fn apply_motion<const F: bool>(
    pose: &mut Pose,
    kind: JointKind,
    axis: &UnitVector3,
    d: Drive,
    q: &[Real],
) {
    let value = d.scale * q[d.var] + d.offset;
    match kind {
        JointKind::Prismatic => {
            pose.translation.vector += pose.rotation * (axis.into_inner() * value);
        }
        JointKind::Revolute | JointKind::Continuous => {
            let (s, c) = sin_cos::<F>(0.5 * value);
            let qj =
                Rotation::new_unchecked(Quaternion::new(c, s * axis.x, s * axis.y, s * axis.z));
            pose.rotation *= qj;
        }
        JointKind::Fixed => {}
    }
}

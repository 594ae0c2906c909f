//! `RobotModel`: a kinematic tree plus per-link collision shapes, built from
//! a parsed URDF ([`UrdfModel`], file-free: the loader fills it).
//!
//! Links are stored in the order of the [`prospect_ik::KinematicTree`] (every
//! parent before its children, the root first), so a link index here is a
//! link index there and in the poses of `fk_all`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Unit, Vector3};

use crate::error::WorldError;
use crate::shape::{CollisionConfig, Geometry, Shape};

/// The kind of a URDF joint that prospect supports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis, unlimited.
    Continuous,
    /// Translation along the axis, within limits.
    Prismatic,
    /// No motion.
    Fixed,
}

/// A joint as parsed from a URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct JointModel {
    /// The joint's name.
    pub name: String,
    /// Its kind.
    pub kind: JointKind,
    /// The parent link's name.
    pub parent: String,
    /// The child link's name.
    pub child: String,
    /// The child frame in the parent frame at joint value 0.
    pub origin: Isometry3<f64>,
    /// The motion axis in the child frame (unit length).
    pub axis: Unit<Vector3<f64>>,
    /// `(lower, upper)` for revolute and prismatic joints.
    pub limits: Option<(f64, f64)>,
    /// `(master joint, multiplier, offset)`: this joint's value is
    /// `multiplier * master + offset`.
    pub mimic: Option<(String, f64, f64)>,
}

/// One `<collision>` element of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionModel {
    /// The geometry's frame in the link frame.
    pub origin: Isometry3<f64>,
    /// The geometry.
    pub geometry: Geometry,
}

/// A link as parsed from a URDF.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinkModel {
    /// The link's name.
    pub name: String,
    /// Its collision elements.
    pub collisions: Vec<CollisionModel>,
}

/// A parsed URDF with every mesh loaded: the input of [`RobotModel::new`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct UrdfModel {
    /// The `<robot name>`.
    pub name: String,
    /// The file it came from (for error messages).
    pub file: PathBuf,
    /// Its links, in file order.
    pub links: Vec<LinkModel>,
    /// Its joints, in file order.
    pub joints: Vec<JointModel>,
}

/// A link of a [`RobotModel`].
#[derive(Debug, Clone)]
pub struct Link {
    /// The link's name.
    pub name: String,
    /// The parent link's index (`None` for the root).
    pub parent: Option<usize>,
    /// The index of the joint that connects it to its parent.
    pub joint: Option<usize>,
    /// Its collision shapes: the parry shape's pose in the link frame, and
    /// the shape.
    pub shapes: Vec<(Isometry3<f64>, Shape)>,
}

/// A robot (or a fixed-base environment): kinematics plus collision shapes.
#[derive(Debug, Clone)]
pub struct RobotModel {
    name: String,
    file: PathBuf,
    links: Vec<Link>,
    joints: Vec<JointModel>,
    link_index: HashMap<String, usize>,
    joint_index: HashMap<String, usize>,
    tree: prospect_ik::KinematicTree,
}

impl RobotModel {
    /// Checks the URDF's structure (unique names, every joint's links exist,
    /// exactly one root, no cycles, mimic masters are movable joints), builds
    /// the collision shapes (each link's meshes in its mode of `collision`: a
    /// [`CollisionMode`](crate::CollisionMode) for all, or a
    /// [`CollisionConfig`] with per-link overrides) and the kinematic tree.
    pub fn new(
        urdf: UrdfModel,
        collision: impl Into<CollisionConfig>,
    ) -> Result<RobotModel, WorldError> {
        let collision = collision.into();
        let file = urdf.file.clone();
        let fname = file_name(&file);
        let mut by_name: HashMap<&str, usize> = HashMap::new();
        for (i, l) in urdf.links.iter().enumerate() {
            if by_name.insert(l.name.as_str(), i).is_some() {
                return Err(WorldError::invalid_urdf(
                    &file,
                    format!("link \"{}\"", l.name),
                    "defined twice",
                ));
            }
        }
        if urdf.links.is_empty() {
            return Err(WorldError::invalid_urdf(&file, "robot", "has no links"));
        }
        let mut joint_index = HashMap::new();
        // parent joint of each link (by file index)
        let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
        for (j, joint) in urdf.joints.iter().enumerate() {
            let el = || format!("joint \"{}\"", joint.name);
            if joint_index.insert(joint.name.clone(), j).is_some() {
                return Err(WorldError::invalid_urdf(&file, el(), "defined twice"));
            }
            if !by_name.contains_key(joint.parent.as_str()) {
                return Err(WorldError::invalid_urdf(
                    &file,
                    el(),
                    format!("parent link \"{}\" does not exist", joint.parent),
                ));
            }
            let Some(&c) = by_name.get(joint.child.as_str()) else {
                return Err(WorldError::invalid_urdf(
                    &file,
                    el(),
                    format!("child link \"{}\" does not exist", joint.child),
                ));
            };
            if let Some(other) = parent_joint[c] {
                return Err(WorldError::invalid_urdf(
                    &file,
                    el(),
                    format!(
                        "link \"{}\" already has parent joint \"{}\"",
                        joint.child, urdf.joints[other].name
                    ),
                ));
            }
            parent_joint[c] = Some(j);
            if let Some((lo, hi)) = joint.limits
                && (lo > hi || lo.is_nan() || hi.is_nan())
            {
                return Err(WorldError::invalid_urdf(
                    &file,
                    el(),
                    format!("lower limit {lo} is above upper limit {hi}"),
                ));
            }
        }
        for joint in &urdf.joints {
            if let Some((master, _, _)) = &joint.mimic {
                let el = format!("joint \"{}\"", joint.name);
                match joint_index.get(master) {
                    None => {
                        return Err(WorldError::invalid_urdf(
                            &file,
                            el,
                            format!("mimic master \"{master}\" is not a joint"),
                        ));
                    }
                    Some(&m) if urdf.joints[m].kind == JointKind::Fixed => {
                        return Err(WorldError::invalid_urdf(
                            &file,
                            el,
                            format!("mimic master \"{master}\" is a fixed joint"),
                        ));
                    }
                    Some(&m) if urdf.joints[m].mimic.is_some() => {
                        return Err(WorldError::invalid_urdf(
                            &file,
                            el,
                            format!("mimic master \"{master}\" is itself a mimic joint"),
                        ));
                    }
                    _ => {}
                }
            }
        }
        let roots: Vec<usize> = (0..urdf.links.len())
            .filter(|&i| parent_joint[i].is_none())
            .collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => {
                return Err(WorldError::invalid_urdf(
                    &file,
                    "robot",
                    "has no root link (the joints form a cycle)",
                ));
            }
            many => {
                let names: Vec<&str> = many
                    .iter()
                    .take(4)
                    .map(|&i| urdf.links[i].name.as_str())
                    .collect();
                return Err(WorldError::invalid_urdf(
                    &file,
                    "robot",
                    format!(
                        "has {} root links (links without a parent joint), e.g. {}",
                        many.len(),
                        names.join(", ")
                    ),
                ));
            }
        };
        // Topological order by breadth-first search from the root.
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
        for joint in &urdf.joints {
            if let (Some(&p), Some(&c)) = (
                by_name.get(joint.parent.as_str()),
                by_name.get(joint.child.as_str()),
            ) {
                children[p].push(c);
            }
        }
        let mut order = vec![root];
        let mut k = 0;
        while k < order.len() {
            let l = order[k];
            order.extend_from_slice(&children[l]);
            k += 1;
            if order.len() > urdf.links.len() {
                break;
            }
        }
        if order.len() != urdf.links.len() {
            return Err(WorldError::invalid_urdf(
                &file,
                "robot",
                "some links are not connected to the root (a cycle?)",
            ));
        }
        let mut links = Vec::with_capacity(order.len());
        let mut specs = Vec::with_capacity(order.len());
        for &old in &order {
            let lm = &urdf.links[old];
            let mut shapes = Vec::with_capacity(lm.collisions.len());
            let mode = collision.mode(&lm.name);
            for (ci, c) in lm.collisions.iter().enumerate() {
                let what = format!("{fname}: link \"{}\" collision {ci}", lm.name);
                let shape = Shape::new(&c.geometry, mode, &what)?;
                shapes.push((c.origin * shape.offset, shape));
            }
            let joint = parent_joint[old];
            specs.push(prospect_ik::LinkSpec {
                name: lm.name.clone(),
                parent: joint.map(|j| {
                    let jm = &urdf.joints[j];
                    (jm.parent.clone(), joint_spec(jm))
                }),
            });
            links.push(Link {
                name: lm.name.clone(),
                parent: None,
                joint,
                shapes,
            });
        }
        let tree = prospect_ik::KinematicTree::new(specs).map_err(|e| WorldError::Kinematics {
            file: file.clone(),
            message: e.to_string(),
        })?;
        // Follow the tree's link order, so that link indices agree with it.
        let mut by_tree: Vec<Option<Link>> = (0..links.len()).map(|_| None).collect();
        for link in links {
            let Some(i) = tree.link_index(&link.name) else {
                return Err(WorldError::Kinematics {
                    file,
                    message: format!("link \"{}\" is missing from the kinematic tree", link.name),
                });
            };
            by_tree[i] = Some(link);
        }
        let mut links: Vec<Link> = by_tree.into_iter().flatten().collect();
        for (i, link) in links.iter_mut().enumerate() {
            link.parent = tree.parent(i);
        }
        let link_index = links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.clone(), i))
            .collect();
        Ok(RobotModel {
            name: urdf.name,
            file,
            links,
            joints: urdf.joints,
            link_index,
            joint_index,
            tree,
        })
    }

    /// The `<robot name>`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The URDF file it was loaded from.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// The URDF's file name, for messages.
    pub fn file_name(&self) -> String {
        file_name(&self.file)
    }

    /// All links, the root first, parents before children.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints, in URDF order.
    pub fn joints(&self) -> &[JointModel] {
        &self.joints
    }

    /// The index of a link by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.link_index.get(name).copied()
    }

    /// A joint by name.
    pub fn joint(&self, name: &str) -> Option<&JointModel> {
        self.joint_index.get(name).map(|&i| &self.joints[i])
    }

    /// The kinematic tree (link indices as in [`RobotModel::links`]).
    pub fn tree(&self) -> &prospect_ik::KinematicTree {
        &self.tree
    }

    /// The index of a link, or an error naming the URDF.
    pub fn require_link(&self, name: &str) -> Result<usize, WorldError> {
        self.link_index(name)
            .ok_or_else(|| WorldError::UnknownLink {
                source_name: self.file_name(),
                link: name.to_string(),
            })
    }
}

fn joint_spec(j: &JointModel) -> prospect_ik::JointSpec {
    prospect_ik::JointSpec {
        name: j.name.clone(),
        kind: match j.kind {
            JointKind::Revolute => prospect_ik::JointKind::Revolute,
            JointKind::Continuous => prospect_ik::JointKind::Continuous,
            JointKind::Prismatic => prospect_ik::JointKind::Prismatic,
            JointKind::Fixed => prospect_ik::JointKind::Fixed,
        },
        origin: j.origin,
        axis: j.axis,
        limits: j
            .limits
            .map(|(lower, upper)| prospect_ik::JointLimits { lower, upper }),
        mimic: j
            .mimic
            .as_ref()
            .map(|(master, multiplier, offset)| prospect_ik::MimicSpec {
                master: master.clone(),
                multiplier: *multiplier,
                offset: *offset,
            }),
    }
}

/// The last component of a path, for messages.
pub(crate) fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

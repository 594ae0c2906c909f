//! `Robot`: a [`RobotModel`] with its [`RobotDescription`], and everything
//! precomputed for fast queries: the links that have collision shapes (with a
//! local bounding box each), the self-collision pairs left after filtering,
//! the arms' kinematic chains and the default configuration.

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use parry3d::bounding_volume::{Aabb, BoundingVolume};
use parry3d::shape::SharedShape;

use crate::convert::pose_from_iso;
use crate::description::{ArmDescription, CameraDescription, RobotDescription};
use crate::error::{WorldError, finite};
use crate::robot_model::RobotModel;

/// One collision shape of a link.
#[derive(Clone)]
pub struct BodyShape {
    /// The shape's pose in the link frame.
    pub pose: Isometry3<f64>,
    /// Whether `pose` is the identity (saves a multiplication per query).
    pub identity: bool,
    /// The shape.
    pub shape: SharedShape,
}

/// A link that takes part in collision checks.
#[derive(Clone)]
pub struct LinkBody {
    /// The link's index in [`RobotModel::links`].
    pub link: usize,
    /// Its shapes.
    pub shapes: Vec<BodyShape>,
    /// The bounding box of all its shapes in the link frame.
    pub local_aabb: Aabb,
}

/// An arm of the robot, resolved against its kinematic tree.
#[derive(Debug, Clone)]
pub struct Arm {
    /// What the description says.
    pub description: ArmDescription,
    /// The chain from the arm's root link to its tool frame.
    pub chain: prospect_ik::Chain,
    /// The arm's root link index.
    pub root_link: usize,
    /// The tool frame's link index.
    pub tool_link: usize,
    /// The gripper's actuated joints as tree variable indices.
    pub gripper_variables: Vec<usize>,
    /// The links that may touch a grasped object.
    pub gripper_links: Vec<usize>,
}

/// The camera, resolved.
#[derive(Debug, Clone)]
pub struct Camera {
    /// What the description says.
    pub description: CameraDescription,
    /// The optical frame's link index.
    pub link: usize,
}

/// A robot ready for queries. Immutable; shared by every fork of a world.
pub struct Robot {
    model: RobotModel,
    description: RobotDescription,
    description_file: PathBuf,
    bodies: Vec<LinkBody>,
    body_of_link: Vec<Option<u32>>,
    allowed: Vec<bool>,
    self_pairs: Vec<[u16; 2]>,
    arms: Vec<Arm>,
    camera: Option<Camera>,
    default_q: Vec<f64>,
    ignored: Vec<bool>,
    /// For each link, the arm whose gripper it belongs to (gripper links and
    /// the tool link).
    gripper_of: Vec<Option<u16>>,
    /// FK of the links collision queries read (see [`Robot::query_fk`]).
    query_fk: prospect_ik::FkSubset,
}

impl std::fmt::Debug for Robot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Robot")
            .field("name", &self.description.name)
            .field("links", &self.model.links().len())
            .field("bodies", &self.bodies.len())
            .field("self_pairs", &self.self_pairs.len())
            .finish()
    }
}

impl Robot {
    /// Checks `description` (read from `description_file`) against `model`
    /// and precomputes the collision data.
    pub fn new(
        model: RobotModel,
        description: RobotDescription,
        description_file: &Path,
    ) -> Result<Robot, WorldError> {
        description.validate(description_file, &model)?;
        let n = model.links().len();
        let err = |table: String, message: String| WorldError::InvalidDescription {
            file: description_file.to_path_buf(),
            table,
            message,
        };
        let mut ignored = vec![false; n];
        for l in &description.collision_filter.ignore_links {
            ignored[model.require_link(l)?] = true;
        }
        // Bodies.
        let mut bodies = Vec::new();
        let mut body_of_link = vec![None; n];
        for (i, link) in model.links().iter().enumerate() {
            if link.shapes.is_empty() || ignored[i] {
                continue;
            }
            let mut aabb = Aabb::new_invalid();
            let shapes: Vec<BodyShape> = link
                .shapes
                .iter()
                .map(|(pose, s)| {
                    aabb.merge(&s.local_aabb.transform_by(&pose_from_iso(pose)));
                    BodyShape {
                        pose: *pose,
                        identity: *pose == Isometry3::identity(),
                        shape: s.shape.clone(),
                    }
                })
                .collect();
            body_of_link[i] = Some(bodies.len() as u32);
            bodies.push(LinkBody {
                link: i,
                shapes,
                local_aabb: aabb,
            });
        }
        // Allowed pairs (by link).
        let mut allowed = vec![false; n * n];
        let mut allow = |a: usize, b: usize| {
            allowed[a * n + b] = true;
            allowed[b * n + a] = true;
        };
        let tree = model.tree();
        // The rigid group of a link: its highest ancestor reached through fixed joints.
        let mut rigid = vec![0usize; n];
        // Nearest ancestor that has a body.
        let mut body_ancestor = vec![None; n];
        for (i, link) in model.links().iter().enumerate() {
            rigid[i] = i;
            if let Some(p) = link.parent {
                let fixed = tree.joint(i).is_some_and(|j| !j.kind.is_movable());
                if fixed {
                    rigid[i] = rigid[p];
                }
                body_ancestor[i] = if body_of_link[p].is_some() {
                    Some(p)
                } else {
                    body_ancestor[p]
                };
                if description.collision_filter.adjacent {
                    allow(i, p);
                    if let Some(a) = body_ancestor[i] {
                        allow(i, a);
                    }
                }
            }
        }
        for a in 0..n {
            for b in 0..a {
                if rigid[a] == rigid[b] {
                    allow(a, b);
                }
            }
        }
        for [a, b] in &description.collision_filter.allow {
            allow(model.require_link(a)?, model.require_link(b)?);
        }
        for i in 0..n {
            allow(i, i);
        }
        let mut self_pairs = Vec::new();
        for (bi, a) in bodies.iter().enumerate() {
            for (bj, b) in bodies.iter().enumerate().skip(bi + 1) {
                if !allowed[a.link * n + b.link] {
                    self_pairs.push([bi as u16, bj as u16]);
                }
            }
        }
        // Arms.
        let mut arms = Vec::new();
        for a in &description.arms {
            let t = || format!("[[arms]] \"{}\"", a.name);
            let chain = tree.chain(&a.root, &a.tool_frame).map_err(|e| {
                err(
                    t(),
                    format!("no chain from \"{}\" to \"{}\": {e}", a.root, a.tool_frame),
                )
            })?;
            let names: Vec<&str> = chain.joint_names().collect();
            if names != a.joints.iter().map(String::as_str).collect::<Vec<_>>() {
                return Err(err(
                    t(),
                    format!(
                        "joints {:?} are not the chain's joints from \"{}\" to \"{}\", which are {:?}",
                        a.joints, a.root, a.tool_frame, names
                    ),
                ));
            }
            let mut gripper_variables = Vec::new();
            let mut gripper_links = Vec::new();
            if let Some(g) = &a.gripper {
                for j in &g.joints {
                    gripper_variables.push(tree.variable_index(j).ok_or_else(|| {
                        err(
                            format!("[[arms]] \"{}\" gripper", a.name),
                            format!("joint \"{j}\": is a mimic joint, not an actuated one"),
                        )
                    })?);
                }
                for l in &g.links {
                    gripper_links.push(model.require_link(l)?);
                }
            }
            arms.push(Arm {
                description: a.clone(),
                root_link: model.require_link(&a.root)?,
                tool_link: model.require_link(&a.tool_frame)?,
                chain,
                gripper_variables,
                gripper_links,
            });
        }
        let camera = match &description.camera {
            Some(c) => Some(Camera {
                description: c.clone(),
                link: model.require_link(&c.frame)?,
            }),
            None => None,
        };
        // Default configuration: zero clamped into the limits, then the
        // joint defaults, then the park poses.
        let mut default_q: Vec<f64> = tree
            .variables()
            .iter()
            .map(|v| v.limits.map_or(0.0, |l| l.clamp(0.0)))
            .collect();
        for (name, v) in &description.joint_defaults {
            let i = tree.variable_index(name).ok_or_else(|| {
                err(
                    "[joint_defaults]".into(),
                    format!("\"{name}\": is a mimic joint, not a variable"),
                )
            })?;
            default_q[i] = *v;
        }
        for arm in &arms {
            for (k, &v) in arm.chain.tree_variables().iter().zip(&arm.description.park) {
                default_q[*k] = v;
            }
        }
        let mut gripper_of = vec![None; n];
        for (k, arm) in arms.iter().enumerate() {
            for &l in arm
                .gripper_links
                .iter()
                .chain(std::iter::once(&arm.tool_link))
            {
                gripper_of[l] = Some(k as u16);
            }
        }
        let mut query_links: Vec<usize> = bodies.iter().map(|b| b.link).collect();
        for arm in &arms {
            query_links.extend([arm.root_link, arm.tool_link]);
            query_links.extend(&arm.gripper_links);
        }
        query_links.extend(camera.as_ref().map(|c| c.link));
        let query_fk = tree
            .fk_subset(&query_links)
            .map_err(|e| WorldError::Kinematics {
                file: model.file().to_path_buf(),
                message: e.to_string(),
            })?;
        Ok(Robot {
            query_fk,
            gripper_of,
            model,
            description,
            description_file: description_file.to_path_buf(),
            bodies,
            body_of_link,
            allowed,
            self_pairs,
            arms,
            camera,
            default_q,
            ignored,
        })
    }

    /// The kinematics and shapes.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The description.
    pub fn description(&self) -> &RobotDescription {
        &self.description
    }

    /// The file the description came from (the URDF for a robot without one).
    pub fn description_file(&self) -> &Path {
        &self.description_file
    }

    /// The links that take part in collision checks.
    pub fn bodies(&self) -> &[LinkBody] {
        &self.bodies
    }

    /// The body index of link `link`, if it takes part in collision checks.
    pub fn body_of_link(&self, link: usize) -> Option<usize> {
        self.body_of_link
            .get(link)
            .copied()
            .flatten()
            .map(|b| b as usize)
    }

    /// The pairs of bodies checked for self-collision (all pairs minus the
    /// allowed ones: adjacent links, links moving rigidly together, the
    /// description's `allow` list).
    pub fn self_collision_pairs(&self) -> &[[u16; 2]] {
        &self.self_pairs
    }

    /// Whether links `a` and `b` may touch.
    pub fn is_allowed(&self, a: usize, b: usize) -> bool {
        let n = self.model.links().len();
        self.allowed.get(a * n + b).copied().unwrap_or(true)
    }

    /// Whether link `link` is excluded from collision checks.
    pub fn is_ignored(&self, link: usize) -> bool {
        self.ignored.get(link).copied().unwrap_or(true)
    }

    /// Whether an object attached to link `attached_to` may touch link
    /// `link`: the same link, or both in the same arm's gripper (its
    /// gripper links and tool frame).
    pub fn object_may_touch(&self, attached_to: usize, link: usize) -> bool {
        if attached_to == link {
            return true;
        }
        match (self.gripper_of.get(attached_to), self.gripper_of.get(link)) {
            (Some(Some(a)), Some(Some(b))) => a == b,
            _ => false,
        }
    }

    /// The forward kinematics that [`CollisionScratch::update`](crate::CollisionScratch::update)
    /// runs: the links with collision shapes, each arm's root, tool frame and
    /// gripper links, the camera frame, and the movable joints above them,
    /// with fixed joints folded into constant offsets.
    pub fn query_fk(&self) -> &prospect_ik::FkSubset {
        &self.query_fk
    }

    /// The arms.
    pub fn arms(&self) -> &[Arm] {
        &self.arms
    }

    /// An arm by name.
    pub fn arm(&self, name: &str) -> Option<&Arm> {
        self.arms.iter().find(|a| a.description.name == name)
    }

    /// The camera, if the description has one.
    pub fn camera(&self) -> Option<&Camera> {
        self.camera.as_ref()
    }

    /// The number of joint variables (the length of a configuration).
    pub fn variable_count(&self) -> usize {
        self.default_q.len()
    }

    /// The default configuration: zero clamped into the limits, then the
    /// description's joint defaults, then every arm's park pose.
    pub fn default_configuration(&self) -> &[f64] {
        &self.default_q
    }

    /// The variable index of joint `name`: an error naming the robot for an
    /// unknown joint, a fixed joint or a mimic joint.
    pub fn variable(&self, name: &str) -> Result<usize, WorldError> {
        self.model
            .tree()
            .variable_index(name)
            .ok_or_else(|| WorldError::UnknownJoint {
                source_name: self.model.file_name(),
                joint: name.to_string(),
            })
    }

    /// Sets joint `name` to `value` in the configuration `q`.
    pub fn set_joint(&self, q: &mut [f64], name: &str, value: f64) -> Result<(), WorldError> {
        let i = self.variable(name)?;
        let value = finite(|| format!("joint \"{name}\""), value)?;
        match q.get_mut(i) {
            Some(slot) => {
                *slot = value;
                Ok(())
            }
            None => Err(WorldError::UnknownJoint {
                source_name: self.model.file_name(),
                joint: name.to_string(),
            }),
        }
    }

    /// The links whose shapes form the robot; `name(link)` for reports.
    pub fn link_name(&self, link: usize) -> &str {
        self.model
            .links()
            .get(link)
            .map_or("?", |l| l.name.as_str())
    }
}

//! `Environment`: the static part of a world, a fixed-base URDF (a kitchen)
//! posed once, its shapes in world coordinates under a bounding volume
//! hierarchy, and its named support surfaces.

use std::collections::HashMap;

use nalgebra::Isometry3;
use parry3d::bounding_volume::Aabb;
use parry3d::math::Pose;
use parry3d::partitioning::{Bvh, BvhBuildStrategy};
use parry3d::shape::SharedShape;

use crate::convert::pose_from_iso;
use crate::error::{WorldError, finite};
use crate::robot_model::RobotModel;
use crate::surface::SupportSurface;

/// One shape of the environment, in world coordinates.
#[derive(Clone)]
pub struct EnvShape {
    /// The environment link it belongs to.
    pub link: u32,
    /// Its world pose (f64).
    pub iso: Isometry3<f64>,
    /// Its world pose (parry).
    pub pose: Pose,
    /// The shape.
    pub shape: SharedShape,
    /// Its world bounding box.
    pub aabb: Aabb,
}

/// A static environment.
pub struct Environment {
    name: String,
    file_name: String,
    link_names: Vec<String>,
    link_poses: Vec<Isometry3<f64>>,
    shapes: Vec<EnvShape>,
    bvh: Bvh,
    surfaces: Vec<SupportSurface>,
    surface_index: HashMap<String, usize>,
}

impl std::fmt::Debug for Environment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Environment")
            .field("name", &self.name)
            .field("links", &self.link_names.len())
            .field("shapes", &self.shapes.len())
            .field("surfaces", &self.surfaces.len())
            .finish()
    }
}

impl Environment {
    /// Poses `model` with its root at the world origin and its joints at the
    /// given values (`(joint, value)`; every other joint at zero clamped into
    /// its limits), and builds the BVH and the support surfaces.
    pub fn new(model: &RobotModel, joints: &[(&str, f64)]) -> Result<Environment, WorldError> {
        let tree = model.tree();
        let mut q: Vec<f64> = tree
            .variables()
            .iter()
            .map(|v| v.limits.map_or(0.0, |l| l.clamp(0.0)))
            .collect();
        for (name, value) in joints {
            let i = tree
                .variable_index(name)
                .ok_or_else(|| WorldError::UnknownJoint {
                    source_name: model.file_name(),
                    joint: name.to_string(),
                })?;
            q[i] = finite(
                || format!("{}: joint \"{name}\"", model.file_name()),
                *value,
            )?;
        }
        let mut poses = vec![Isometry3::identity(); tree.link_count()];
        tree.fk_all(&q, &Isometry3::identity(), &mut poses)
            .map_err(|e| WorldError::Kinematics {
                file: model.file().to_path_buf(),
                message: e.to_string(),
            })?;
        let mut shapes = Vec::new();
        for (i, link) in model.links().iter().enumerate() {
            for (local, s) in &link.shapes {
                let iso = poses[i] * local;
                let pose = pose_from_iso(&iso);
                shapes.push(EnvShape {
                    link: i as u32,
                    iso,
                    pose,
                    shape: s.shape.clone(),
                    aabb: s.local_aabb.transform_by(&pose),
                });
            }
        }
        let aabbs: Vec<Aabb> = shapes.iter().map(|s| s.aabb).collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        let link_names: Vec<String> = model.links().iter().map(|l| l.name.clone()).collect();
        let surfaces = crate::surface::compute_surfaces(&link_names, &poses, &shapes);
        let surface_index = surfaces
            .iter()
            .enumerate()
            .map(|(i, s)| (s.name.clone(), i))
            .collect();
        Ok(Environment {
            name: model.name().to_string(),
            file_name: model.file_name(),
            link_names,
            link_poses: poses,
            shapes,
            bvh,
            surfaces,
            surface_index,
        })
    }

    /// An environment without any shape (open space).
    pub fn empty() -> Environment {
        Environment {
            name: "empty".into(),
            file_name: "empty".into(),
            link_names: Vec::new(),
            link_poses: Vec::new(),
            shapes: Vec::new(),
            bvh: Bvh::new(),
            surfaces: Vec::new(),
            surface_index: HashMap::new(),
        }
    }

    /// The URDF's `<robot name>`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The environment's link names (index = link index).
    pub fn link_names(&self) -> &[String] {
        &self.link_names
    }

    /// The world pose of link `name`.
    pub fn link_pose(&self, name: &str) -> Result<&Isometry3<f64>, WorldError> {
        self.link_names
            .iter()
            .position(|l| l == name)
            .and_then(|i| self.link_poses.get(i))
            .ok_or_else(|| WorldError::UnknownLink {
                source_name: self.file_name.clone(),
                link: name.to_string(),
            })
    }

    /// All shapes in world coordinates.
    pub fn shapes(&self) -> &[EnvShape] {
        &self.shapes
    }

    /// The BVH over [`shapes`](Self::shapes) (leaf index = shape index).
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// The support surfaces, one per link with a horizontal top face.
    pub fn surfaces(&self) -> &[SupportSurface] {
        &self.surfaces
    }

    /// The support surface named `name` (an environment link's name).
    pub fn surface_region(&self, name: &str) -> Result<&SupportSurface, WorldError> {
        self.surface_index
            .get(name)
            .map(|&i| &self.surfaces[i])
            .ok_or_else(|| WorldError::UnknownSurface {
                source_name: self.file_name.clone(),
                surface: name.to_string(),
            })
    }

    /// The name of link `link` (`"?"` for an index out of range).
    pub fn link_name(&self, link: usize) -> &str {
        self.link_names.get(link).map_or("?", String::as_str)
    }
}

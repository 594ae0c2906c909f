//! Object visibility from the robot's camera: the field of view (a frustum
//! in the camera's optical frame: z forward, x right, y down) plus ray casts
//! for occlusion by the environment, other objects and the robot itself.
//!
//! An object is sampled at its centre and at the eight corners of its
//! bounding box pulled 20% towards the centre. A sample is seen if it lies in
//! the frustum and the ray from the camera to it hits nothing else first;
//! the object is visible if at least [`VisibilityConfig::min_visible_fraction`]
//! of its samples are seen.

use nalgebra::Point3;
use parry3d::query::{Ray, RayCast};

use crate::collision::{Body, CollisionScratch};
use crate::convert::{vec_from_na, vec_from_point};
use crate::error::WorldError;
use crate::world::World;

/// Tunables of [`object_visibility`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VisibilityConfig {
    /// The share of samples that must be seen (0..=1).
    pub min_visible_fraction: f64,
}

impl Default for VisibilityConfig {
    fn default() -> Self {
        VisibilityConfig {
            min_visible_fraction: 0.3,
        }
    }
}

/// What the camera sees of an object.
#[derive(Debug, Clone, PartialEq)]
pub struct Visibility {
    /// Whether enough samples were seen.
    pub visible: bool,
    /// The share of samples inside the field of view.
    pub in_view_fraction: f64,
    /// The share of samples inside the field of view and not occluded.
    pub visible_fraction: f64,
    /// The bodies that hid samples, each once.
    pub occluders: Vec<Body>,
}

/// How well the robot's camera sees object `object` in `world`.
pub fn object_visibility(
    world: &World,
    scratch: &mut CollisionScratch,
    object: &str,
    config: &VisibilityConfig,
) -> Result<Visibility, WorldError> {
    let statics = world.statics();
    let robot = statics.robot();
    let camera = robot
        .camera()
        .ok_or_else(|| WorldError::InvalidDescription {
            file: robot.description_file().to_path_buf(),
            table: "[camera]".into(),
            message: "the robot has no camera".into(),
        })?;
    let target = statics.object_index(object)?;
    scratch.update(robot, statics.objects(), world.state())?;
    let cam = scratch.link_poses()[camera.link];
    let d = &camera.description;
    let (tan_h, tan_v) = (
        (d.horizontal_fov_deg.to_radians() / 2.0).tan(),
        (d.vertical_fov_deg.to_radians() / 2.0).tan(),
    );
    let model = &statics.objects()[target];
    let opose = scratch.object_poses()[target];
    let (mins, maxs) = (model.local_aabb.mins, model.local_aabb.maxs);
    let c = (mins + maxs) * 0.5;
    let mut samples = vec![Point3::new(f64::from(c.x), f64::from(c.y), f64::from(c.z))];
    for k in 0..8 {
        let x = if k & 1 == 0 { mins.x } else { maxs.x };
        let y = if k & 2 == 0 { mins.y } else { maxs.y };
        let z = if k & 4 == 0 { mins.z } else { maxs.z };
        let p = c + (parry3d::math::Vector::new(x, y, z) - c) * 0.8;
        samples.push(Point3::new(f64::from(p.x), f64::from(p.y), f64::from(p.z)));
    }
    let origin = vec_from_na(&cam.translation.vector);
    let env = statics.environment();
    let (mut in_view, mut seen) = (0usize, 0usize);
    let mut occluders: Vec<Body> = Vec::new();
    // Robot shapes that contain the camera (its own housing) cannot occlude.
    let mut robot_shapes = Vec::new();
    for (b, body) in robot.bodies().iter().enumerate() {
        for (s, pose) in body.shapes.iter().zip(scratch.body_shape_poses(robot, b)) {
            if !s.shape.contains_point(pose, origin) {
                robot_shapes.push((body.link, *pose, s.shape.clone()));
            }
        }
    }
    for p in &samples {
        let world_p = opose * p;
        let local = cam.inverse_transform_point(&world_p);
        let z = local.z;
        if !(z >= d.range[0]
            && z <= d.range[1]
            && local.x.abs() <= z * tan_h
            && local.y.abs() <= z * tan_v)
        {
            continue;
        }
        in_view += 1;
        let to = vec_from_point(&world_p) - origin;
        let dist = to.length();
        if dist <= 1e-6 {
            seen += 1;
            continue;
        }
        let ray = Ray::new(origin, to / dist);
        let max = dist - 1e-3;
        let mut hit: Option<Body> = None;
        for e in env.shapes() {
            if e.aabb.intersects_local_ray(&ray, max) && e.shape.intersects_ray(&e.pose, &ray, max)
            {
                hit = Some(Body::Environment(e.link as usize));
                break;
            }
        }
        if hit.is_none() {
            for (i, o) in statics.objects().iter().enumerate() {
                let pose =
                    crate::convert::pose_from_iso(&(scratch.object_poses()[i] * o.shape_offset));
                if i != target && o.shape.intersects_ray(&pose, &ray, max) {
                    hit = Some(Body::Object(i));
                    break;
                }
            }
        }
        if hit.is_none() {
            for (link, pose, shape) in &robot_shapes {
                if shape.intersects_ray(pose, &ray, max) {
                    hit = Some(Body::RobotLink(*link));
                    break;
                }
            }
        }
        match hit {
            None => seen += 1,
            Some(b) => {
                if !occluders.contains(&b) {
                    occluders.push(b);
                }
            }
        }
    }
    let n = samples.len() as f64;
    let visible_fraction = seen as f64 / n;
    Ok(Visibility {
        visible: seen > 0 && visible_fraction >= config.min_visible_fraction,
        in_view_fraction: in_view as f64 / n,
        visible_fraction,
        occluders,
    })
}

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
use parry3d::bounding_volume::BoundingVolume;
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
///
/// Only samples inside the field of view cast rays, and each ray meets a
/// robot shape only if it passes through the shape's body bound first, so
/// an object out of view costs one forward-kinematics update and nine
/// frustum tests. Whether a robot shape contains the camera (its own
/// housing, which cannot occlude) is decided once per call, for the shapes
/// a ray hits.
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
    let opose = scratch.object_poses()[target];
    let samples = sample_points(&statics.objects()[target].local_aabb);
    let n = samples.len() as f64;
    let origin = vec_from_na(&cam.translation.vector);
    let env = statics.environment();
    let (mut in_view, mut seen) = (0usize, 0usize);
    let mut occluders: Vec<Body> = Vec::new();
    // Per robot shape: 0 not yet known, HOUSING if it contains the camera,
    // OUTSIDE if not. Sized on the first ray that reaches the robot.
    let mut housing: Vec<u8> = Vec::new();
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
                if i != target
                    && scratch.object_bounds()[i]
                        .loosened(BOUND_MARGIN)
                        .intersects_local_ray(&ray, max)
                    && o.shape
                        .intersects_ray(&scratch.object_shape_poses()[i], &ray, max)
                {
                    hit = Some(Body::Object(i));
                    break;
                }
            }
        }
        if hit.is_none() {
            hit = robot_occluder(world, scratch, &ray, max, &mut housing).map(Body::RobotLink);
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
    let visible_fraction = seen as f64 / n;
    Ok(Visibility {
        visible: seen > 0 && visible_fraction >= config.min_visible_fraction,
        in_view_fraction: in_view as f64 / n,
        visible_fraction,
        occluders,
    })
}

/// Slack of the bounds a ray must pass before its shapes are tested: far
/// above the f32 rounding of the bounds, so no hit is missed.
const BOUND_MARGIN: f32 = 1e-3;
/// `housing` entry: the shape contains the camera.
const HOUSING: u8 = 1;
/// `housing` entry: the shape does not contain the camera.
const OUTSIDE: u8 = 2;

/// The samples of an object with bounding box `aabb` (object frame): its
/// centre and the box's eight corners pulled 20% towards it.
fn sample_points(aabb: &parry3d::bounding_volume::Aabb) -> [Point3<f64>; 9] {
    let (mins, maxs) = (aabb.mins, aabb.maxs);
    let c = (mins + maxs) * 0.5;
    let mut samples = [Point3::new(f64::from(c.x), f64::from(c.y), f64::from(c.z)); 9];
    for (k, s) in samples.iter_mut().skip(1).enumerate() {
        let x = if k & 1 == 0 { mins.x } else { maxs.x };
        let y = if k & 2 == 0 { mins.y } else { maxs.y };
        let z = if k & 4 == 0 { mins.z } else { maxs.z };
        let p = c + (parry3d::math::Vector::new(x, y, z) - c) * 0.8;
        *s = Point3::new(f64::from(p.x), f64::from(p.y), f64::from(p.z));
    }
    samples
}

/// The link of the first robot shape (bodies in order, each body's shapes
/// in order) that `ray` hits within `max`, leaving out shapes that contain
/// the ray's origin (the camera's own housing).
fn robot_occluder(
    world: &World,
    scratch: &mut CollisionScratch,
    ray: &Ray,
    max: f32,
    housing: &mut Vec<u8>,
) -> Option<usize> {
    let robot = world.statics().robot();
    if housing.is_empty() {
        housing.resize(scratch.shapes(), 0);
    }
    for (b, body) in robot.bodies().iter().enumerate().take(scratch.bodies()) {
        if !scratch
            .body_bound(b, BOUND_MARGIN)
            .intersects_local_ray(ray, max)
        {
            continue;
        }
        let first = scratch.first_shape(b);
        let poses = scratch.body_shape_poses(robot, b);
        for (k, (s, pose)) in body.shapes.iter().zip(poses).enumerate() {
            if !s.shape.intersects_ray(pose, ray, max) {
                continue;
            }
            let known = housing.get_mut(first + k)?;
            if *known == 0 {
                *known = if s.shape.contains_point(pose, ray.origin) {
                    HOUSING
                } else {
                    OUTSIDE
                };
            }
            if *known == OUTSIDE {
                return Some(body.link);
            }
        }
    }
    None
}

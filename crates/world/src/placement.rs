//! Placement stability (CRAM's check-placing-pose-stability): after an
//! object is put down, a short rapier3d simulation lets it settle on the
//! static environment and reports whether it stayed where it was put.
//!
//! Only the environment shapes near the object take part (those whose boxes
//! come within [`StabilityConfig::neighbourhood`] of the object's box), as
//! fixed colliders; other free objects are fixed colliders too; the robot is
//! not simulated. Gravity is −z.

use nalgebra::Vector3;
use parry3d::bounding_volume::BoundingVolume;
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder};

use crate::convert::{iso_from_pose, pose_from_iso};
use crate::error::WorldError;
use crate::world::World;

/// Tunables of [`placement_stability`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilityConfig {
    /// Simulated time in seconds.
    pub duration: f64,
    /// Time step in seconds.
    pub dt: f64,
    /// Largest displacement (metres) that still counts as stable.
    pub max_displacement: f64,
    /// Largest tilt of the object's z axis (radians) that still counts as
    /// stable.
    pub max_tilt: f64,
    /// Environment shapes this close (metres) to the object take part.
    pub neighbourhood: f32,
    /// Friction coefficient of every contact.
    pub friction: f32,
}

impl Default for StabilityConfig {
    fn default() -> Self {
        StabilityConfig {
            duration: 0.5,
            dt: 1.0 / 240.0,
            max_displacement: 0.02,
            max_tilt: 10f64.to_radians(),
            neighbourhood: 0.3,
            friction: 0.7,
        }
    }
}

/// The outcome of a settling simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityReport {
    /// Whether displacement and tilt stayed under the thresholds.
    pub stable: bool,
    /// How far the object's origin moved (metres).
    pub displacement: f64,
    /// How far its z axis tilted (radians).
    pub tilt: f64,
    /// Where it came to rest.
    pub final_pose: nalgebra::Isometry3<f64>,
}

/// Simulates object `object` of `world` (which must not be attached)
/// settling from its current pose.
pub fn placement_stability(
    world: &World,
    object: &str,
    config: &StabilityConfig,
) -> Result<StabilityReport, WorldError> {
    let statics = world.statics();
    let i = statics.object_index(object)?;
    if world.state().objects[i].attached.is_some() {
        return Err(WorldError::InvalidGeometry {
            what: format!("object \"{object}\""),
            message: "is attached to the robot; detach it before checking a placement".into(),
        });
    }
    if !(config.dt > 0.0
        && config.duration >= 0.0
        && config.dt.is_finite()
        && config.duration.is_finite())
    {
        return Err(WorldError::InvalidGeometry {
            what: "stability config".into(),
            message: "dt must be positive and duration non-negative".into(),
        });
    }
    let model = &statics.objects()[i];
    let start = world.state().objects[i].pose;
    let aabb = model
        .local_aabb
        .transform_by(&pose_from_iso(&start))
        .loosened(config.neighbourhood.max(0.0));
    let mut phys = PhysicsWorld {
        gravity: parry3d::math::Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    phys.integration_parameters.dt = config.dt as f32;
    let env = statics.environment();
    for e in env
        .bvh()
        .intersect_aabb(&aabb)
        .filter_map(|c| env.shapes().get(c as usize))
    {
        phys.insert(
            RigidBodyBuilder::fixed().pose(e.pose),
            ColliderBuilder::new(e.shape.clone()).friction(config.friction),
        );
    }
    for (j, (o, st)) in statics
        .objects()
        .iter()
        .zip(&world.state().objects)
        .enumerate()
    {
        if j == i || st.attached.is_some() {
            continue;
        }
        let p = pose_from_iso(&(st.pose * o.shape_offset));
        if o.local_aabb
            .transform_by(&pose_from_iso(&st.pose))
            .intersects(&aabb)
        {
            phys.insert(
                RigidBodyBuilder::fixed().pose(p),
                ColliderBuilder::new(o.shape.clone()).friction(config.friction),
            );
        }
    }
    let (handle, _) = phys.insert(
        RigidBodyBuilder::dynamic()
            .pose(pose_from_iso(&start))
            .ccd_enabled(true),
        ColliderBuilder::new(model.shape.clone())
            .position(pose_from_iso(&model.shape_offset))
            .friction(config.friction)
            .density(500.0),
    );
    let steps = (config.duration / config.dt).ceil() as usize;
    for _ in 0..steps {
        phys.step();
    }
    let end = phys
        .bodies
        .get(handle)
        .map(|b| iso_from_pose(b.position()))
        .unwrap_or(start);
    let displacement = (end.translation.vector - start.translation.vector).norm();
    let (z0, z1) = (start.rotation * Vector3::z(), end.rotation * Vector3::z());
    let tilt = z0.dot(&z1).clamp(-1.0, 1.0).acos();
    let finite = displacement.is_finite() && tilt.is_finite();
    Ok(StabilityReport {
        stable: finite && displacement <= config.max_displacement && tilt <= config.max_tilt,
        displacement,
        tilt,
        final_pose: end,
    })
}

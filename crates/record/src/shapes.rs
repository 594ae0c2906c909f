//! Collision shapes as foxglove scene entities, so a recording shows the
//! environment, the objects and the robot without their URDF: boxes, balls
//! and cylinders as primitives, convex hulls and meshes as triangle lists.

use foxglove::schemas::{
    Color, CubePrimitive, CylinderPrimitive, SceneEntity, SpherePrimitive, TriangleListPrimitive,
};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d::shape::SharedShape;
use prospect_world::World;
use prospect_world::convert::{iso_from_pose, na_from_vec};

use crate::convert::{pose, rgba, vector};
use crate::topics::{StreamName, WORLD_FRAME};

/// The environment's colour.
pub fn environment_color() -> Color {
    rgba(0.75, 0.72, 0.66, 1.0)
}

/// The robot's colour in the reality stream.
pub fn reality_color() -> Color {
    rgba(0.35, 0.45, 0.60, 1.0)
}

/// The robot's colour in rollout streams (translucent, to compare).
pub fn rollout_color() -> Color {
    rgba(0.30, 0.75, 0.45, 0.35)
}

/// Objects' colour.
pub fn object_color() -> Color {
    rgba(0.95, 0.85, 0.20, 1.0)
}

/// Colliding links and objects.
pub fn collision_color() -> Color {
    rgba(0.95, 0.10, 0.10, 0.9)
}

/// Adds the primitives of `shape`, posed at `at` in the entity's frame.
pub fn add_shape(entity: &mut SceneEntity, shape: &SharedShape, at: &Isometry3<f64>, color: Color) {
    if let Some(c) = shape.as_cuboid() {
        entity.cubes.push(CubePrimitive {
            pose: Some(pose(at)),
            size: Some(vector(&(na_from_vec(c.half_extents) * 2.0))),
            color: Some(color),
        });
    } else if let Some(b) = shape.as_ball() {
        let d = f64::from(b.radius) * 2.0;
        entity.spheres.push(SpherePrimitive {
            pose: Some(pose(at)),
            size: Some(vector(&Vector3::new(d, d, d))),
            color: Some(color),
        });
    } else if let Some(c) = shape.as_cylinder() {
        // parry's cylinder stands on y, foxglove's on z.
        let turn =
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2);
        let d = f64::from(c.radius) * 2.0;
        entity.cylinders.push(CylinderPrimitive {
            pose: Some(pose(&(at * turn))),
            size: Some(vector(&Vector3::new(d, d, f64::from(c.half_height) * 2.0))),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: Some(color),
        });
    } else if let Some(h) = shape.as_convex_polyhedron() {
        let (vertices, triangles) = h.to_trimesh();
        push_triangles(entity, &vertices, &triangles, at, color);
    } else if let Some(m) = shape.as_trimesh() {
        push_triangles(entity, m.vertices(), m.indices(), at, color);
    } else if let Some(c) = shape.as_compound() {
        for (p, s) in c.shapes() {
            add_shape(entity, s, &(at * iso_from_pose(p)), color);
        }
    }
}

fn push_triangles(
    entity: &mut SceneEntity,
    vertices: &[parry3d::math::Vector],
    triangles: &[[u32; 3]],
    at: &Isometry3<f64>,
    color: Color,
) {
    let points = triangles
        .iter()
        .flatten()
        .filter_map(|&i| vertices.get(i as usize))
        .map(|v| foxglove::schemas::Point3 {
            x: f64::from(v.x),
            y: f64::from(v.y),
            z: f64::from(v.z),
        })
        .collect();
    entity.triangles.push(TriangleListPrimitive {
        pose: Some(pose(at)),
        points,
        color: Some(color),
        colors: Vec::new(),
        indices: Vec::new(),
    });
}

/// An entity with `id` in `frame`, frame-locked (it moves with the frame).
pub fn entity(id: String, frame: String) -> SceneEntity {
    SceneEntity {
        id,
        frame_id: frame,
        frame_locked: true,
        ..SceneEntity::default()
    }
}

/// The environment of `world`, one entity per link with shapes, in the world frame.
pub fn environment_entities(world: &World) -> Vec<SceneEntity> {
    let env = world.statics().environment();
    let mut by_link: Vec<SceneEntity> = env
        .link_names()
        .iter()
        .map(|n| entity(format!("environment/{n}"), WORLD_FRAME.to_owned()))
        .collect();
    for s in env.shapes() {
        if let Some(e) = by_link.get_mut(s.link as usize) {
            add_shape(e, &s.shape, &s.iso, environment_color());
        }
    }
    by_link.retain(|e| !is_empty(e));
    by_link
}

/// The robot's collision shapes (one entity per link, in the link's frame
/// of `stream`) and the objects (one per object, in its frame).
pub fn robot_and_object_entities(
    world: &World,
    stream: &StreamName,
    robot: Color,
) -> Vec<SceneEntity> {
    let statics = world.statics();
    let r = statics.robot();
    let mut out = Vec::new();
    for body in r.bodies() {
        let name = r.link_name(body.link);
        let mut e = entity(format!("{}/robot/{name}", stream.name), stream.frame(name));
        for s in &body.shapes {
            add_shape(&mut e, &s.shape, &s.pose, robot);
        }
        out.push(e);
    }
    for o in statics.objects() {
        let mut e = entity(
            format!("{}/object/{}", stream.name, o.name),
            stream.frame(&o.name),
        );
        add_shape(&mut e, &o.shape, &o.shape_offset, object_color());
        out.push(e);
    }
    out
}

/// The shapes of robot link `link` (its index in the model) as they stand in
/// `world`, in the world frame, in `color`; `None` if it has none.
pub fn link_in_world(world: &World, link: usize, id: String, color: Color) -> Option<SceneEntity> {
    let r = world.statics().robot();
    let body = r.bodies().get(r.body_of_link(link)?)?;
    let at = world.link_pose(r.link_name(link)).ok()?;
    let mut e = entity(id, WORLD_FRAME.to_owned());
    e.frame_locked = false;
    for s in &body.shapes {
        add_shape(&mut e, &s.shape, &(at * s.pose), color);
    }
    Some(e)
}

/// Object `name` as it stands in `world`, in the world frame.
pub fn object_in_world(world: &World, name: &str, id: String, color: Color) -> Option<SceneEntity> {
    let statics = world.statics();
    let o = statics.objects().get(statics.object_index(name).ok()?)?;
    let at = world.object_pose(name).ok()?;
    let mut e = entity(id, WORLD_FRAME.to_owned());
    e.frame_locked = false;
    add_shape(&mut e, &o.shape, &(at * o.shape_offset), color);
    Some(e)
}

fn is_empty(e: &SceneEntity) -> bool {
    e.cubes.is_empty()
        && e.spheres.is_empty()
        && e.cylinders.is_empty()
        && e.triangles.is_empty()
        && e.arrows.is_empty()
        && e.texts.is_empty()
}

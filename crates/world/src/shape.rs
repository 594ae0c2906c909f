//! Collision shapes: URDF geometry (boxes, cylinders, spheres, meshes) turned
//! into parry shapes, convex hulls by default and exact triangle meshes on
//! request.
//!
//! A shape is described in the frame of its URDF `<collision>` element. parry's
//! cylinder stands on its y axis while URDF's stands on z, so a cylinder
//! carries a fixed correction rotation ([`Shape::offset`]); boxes, spheres and
//! meshes have none.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d::bounding_volume::Aabb;
use parry3d::math::Vector;
use parry3d::shape::SharedShape;

use crate::error::WorldError;

/// How meshes become collision shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CollisionMode {
    /// The convex hull of each mesh (fast, conservative; the default).
    #[default]
    Convex,
    /// The exact triangles of each mesh (slower; concave parts stay open).
    Mesh,
}

/// A triangle mesh in metres, already scaled and converted to z-up.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions.
    pub vertices: Vec<[f32; 3]>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

/// A geometric primitive or mesh, as a URDF or an object model describes it.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box centred on its frame, with full side lengths (x, y, z).
    Box {
        /// Side lengths in metres.
        size: [f64; 3],
    },
    /// A cylinder centred on its frame, its axis along z.
    Cylinder {
        /// Radius in metres.
        radius: f64,
        /// Length along z in metres.
        length: f64,
    },
    /// A sphere centred on its frame.
    Sphere {
        /// Radius in metres.
        radius: f64,
    },
    /// A triangle mesh in its frame.
    Mesh(MeshData),
}

/// A parry shape ready for queries, with its local bounding box.
#[derive(Clone)]
pub struct Shape {
    /// The parry shape (shared, immutable).
    pub shape: SharedShape,
    /// The pose of the parry shape in the geometry's frame (identity except
    /// for cylinders, whose axis parry puts on y).
    pub offset: Isometry3<f64>,
    /// The bounding box of `shape` in its own frame.
    pub local_aabb: Aabb,
}

impl std::fmt::Debug for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Shape")
            .field("type", &self.shape.shape_type())
            .field("local_aabb", &self.local_aabb)
            .finish()
    }
}

impl Shape {
    /// What the shape is, for reports: `box`, `cylinder`, `ball`,
    /// `convex hull (N vertices)` or `triangle mesh (N triangles)`.
    pub fn describe(&self) -> String {
        if let Some(c) = self.shape.as_convex_polyhedron() {
            return format!("convex hull ({} vertices)", c.points().len());
        }
        if let Some(m) = self.shape.as_trimesh() {
            return format!("triangle mesh ({} triangles)", m.indices().len());
        }
        match self.shape.shape_type() {
            parry3d::shape::ShapeType::Cuboid => "box".into(),
            other => format!("{other:?}").to_lowercase(),
        }
    }

    /// Builds the parry shape of `geometry`. `what` names the element in
    /// errors (e.g. `pr2.urdf: link "base_link" collision 0`).
    pub fn new(geometry: &Geometry, mode: CollisionMode, what: &str) -> Result<Shape, WorldError> {
        let bad = |message: String| WorldError::InvalidGeometry {
            what: what.to_string(),
            message,
        };
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v as f32)
            } else {
                Err(bad(format!("{name} must be positive and finite, got {v}")))
            }
        };
        let mut offset = Isometry3::identity();
        let shape = match geometry {
            Geometry::Box { size } => SharedShape::cuboid(
                positive("box size x", size[0])? / 2.0,
                positive("box size y", size[1])? / 2.0,
                positive("box size z", size[2])? / 2.0,
            ),
            Geometry::Cylinder { radius, length } => {
                offset = Isometry3::from_parts(
                    nalgebra::Translation3::identity(),
                    UnitQuaternion::from_axis_angle(
                        &Vector3::x_axis(),
                        std::f64::consts::FRAC_PI_2,
                    ),
                );
                SharedShape::cylinder(
                    positive("cylinder length", *length)? / 2.0,
                    positive("cylinder radius", *radius)?,
                )
            }
            Geometry::Sphere { radius } => SharedShape::ball(positive("sphere radius", *radius)?),
            Geometry::Mesh(mesh) => mesh_shape(mesh, mode).map_err(bad)?,
        };
        let local_aabb = shape.compute_local_aabb();
        Ok(Shape {
            shape,
            offset,
            local_aabb,
        })
    }
}

fn mesh_shape(mesh: &MeshData, mode: CollisionMode) -> Result<SharedShape, String> {
    if mesh.vertices.is_empty() || mesh.triangles.is_empty() {
        return Err("the mesh has no triangles".into());
    }
    if mesh.vertices.iter().flatten().any(|c| !c.is_finite()) {
        return Err("the mesh has a vertex that is not finite".into());
    }
    let n = mesh.vertices.len() as u32;
    if mesh.triangles.iter().flatten().any(|&i| i >= n) {
        return Err("a triangle refers to a vertex that does not exist".into());
    }
    let points: Vec<Vector> = mesh
        .vertices
        .iter()
        .map(|v| Vector::new(v[0], v[1], v[2]))
        .collect();
    match mode {
        CollisionMode::Convex => SharedShape::convex_hull(&points).ok_or_else(|| {
            "its convex hull is degenerate (all vertices on a plane or a line?)".to_string()
        }),
        CollisionMode::Mesh => SharedShape::trimesh(points, mesh.triangles.clone())
            .map_err(|e| format!("not a valid triangle mesh: {e}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_stands_on_z() {
        let s = Shape::new(
            &Geometry::Cylinder {
                radius: 0.1,
                length: 1.0,
            },
            CollisionMode::Convex,
            "t",
        )
        .unwrap();
        let aabb = s
            .local_aabb
            .transform_by(&crate::convert::pose_from_iso(&s.offset));
        assert!((aabb.maxs.z - 0.5).abs() < 1e-5, "{aabb:?}");
        assert!((aabb.maxs.x - 0.1).abs() < 1e-5);
    }

    #[test]
    fn bad_geometry_is_an_error() {
        let e = Shape::new(
            &Geometry::Sphere { radius: -1.0 },
            CollisionMode::Convex,
            "x.urdf: link \"a\"",
        )
        .unwrap_err();
        assert!(e.to_string().contains("link \"a\""), "{e}");
        let empty = MeshData::default();
        assert!(Shape::new(&Geometry::Mesh(empty), CollisionMode::Convex, "m").is_err());
    }
}

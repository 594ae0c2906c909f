//! Collision shapes: URDF geometry (boxes, cylinders, spheres, meshes) turned
//! into parry shapes. A mesh becomes one of three shapes ([`CollisionMode`]):
//! its convex hull, a union of convex parts from parry's approximate convex
//! decomposition (V-HACD, [`decomposition_parameters`]), or its exact
//! triangles under a BVH.
//!
//! A shape is described in the frame of its URDF `<collision>` element. parry's
//! cylinder stands on its y axis while URDF's stands on z, so a cylinder
//! carries a fixed correction rotation ([`Shape::offset`]); boxes, spheres and
//! meshes have none.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d::bounding_volume::Aabb;
use parry3d::math::{Pose, Vector};
use parry3d::shape::SharedShape;
use parry3d::transformation::vhacd::{VHACD, VHACDParameters};
use parry3d::transformation::voxelization::FillMode;

use crate::error::WorldError;

/// How meshes become collision shapes (boxes, cylinders and spheres are
/// exact in every mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CollisionMode {
    /// The convex hull of each mesh: fast and conservative, but a sink basin
    /// or the space under a table top becomes solid. The default of robots.
    #[default]
    Convex,
    /// A union of convex parts from parry's approximate convex decomposition
    /// (V-HACD with [`decomposition_parameters`]): concave parts stay open,
    /// enclosed volumes stay solid, and queries stay convex-fast. The loader
    /// caches decompositions on disk (see `loader`); the default of scenes'
    /// environments.
    Decomposition,
    /// The exact triangles of each mesh under a BVH: concave parts stay open,
    /// but only the surface collides (a shape wholly inside a closed mesh does
    /// not touch it).
    Mesh,
}

impl CollisionMode {
    /// The mode's name as scene and description files write it.
    pub fn name(self) -> &'static str {
        match self {
            CollisionMode::Convex => "convex",
            CollisionMode::Decomposition => "decomposition",
            CollisionMode::Mesh => "mesh",
        }
    }
}

/// A collision mode for every link of a URDF, with per-link overrides.
///
/// In TOML it is either one mode, `"decomposition"`, or a table
/// `{ default = "decomposition", links = { sink_area = "mesh" } }`.
///
/// ```
/// use prospect_world::{CollisionConfig, CollisionMode};
/// #[derive(serde::Deserialize)]
/// struct Scene { collision: CollisionConfig }
/// let one: Scene = toml::from_str(r#"collision = "mesh""#).unwrap();
/// assert_eq!(one.collision.mode("any_link"), CollisionMode::Mesh);
/// let per_link: Scene = toml::from_str(
///     r#"collision = { default = "decomposition", links = { sink_area = "mesh" } }"#,
/// ).unwrap();
/// assert_eq!(per_link.collision.mode("sink_area"), CollisionMode::Mesh);
/// assert_eq!(per_link.collision.mode("oven"), CollisionMode::Decomposition);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(from = "CollisionConfigRepr")]
pub struct CollisionConfig {
    /// The mode of every link without an override.
    pub default: CollisionMode,
    /// Per-link modes, by link name.
    pub links: BTreeMap<String, CollisionMode>,
}

impl CollisionConfig {
    /// The mode of link `link`.
    pub fn mode(&self, link: &str) -> CollisionMode {
        self.links.get(link).copied().unwrap_or(self.default)
    }
}

impl From<CollisionMode> for CollisionConfig {
    fn from(default: CollisionMode) -> Self {
        CollisionConfig {
            default,
            links: BTreeMap::new(),
        }
    }
}

#[derive(serde::Deserialize)]
#[serde(
    untagged,
    expecting = "expected \"convex\", \"decomposition\", \"mesh\" or a table { default = MODE, links = { LINK = MODE } }"
)]
enum CollisionConfigRepr {
    One(CollisionMode),
    Table(CollisionTable),
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct CollisionTable {
    #[serde(default)]
    default: CollisionMode,
    #[serde(default)]
    links: BTreeMap<String, CollisionMode>,
}

impl From<CollisionConfigRepr> for CollisionConfig {
    fn from(r: CollisionConfigRepr) -> Self {
        match r {
            CollisionConfigRepr::One(m) => m.into(),
            CollisionConfigRepr::Table(t) => CollisionConfig {
                default: t.default,
                links: t.links,
            },
        }
    }
}

/// The V-HACD parameters of [`CollisionMode::Decomposition`]: parry's
/// defaults (a 64-voxel grid along the longest side, concavity 0.01,
/// flood fill) except for a finer concavity and a bound on the parts per
/// mesh.
///
/// The voxel grid only chooses where to cut: each part is the exact convex
/// hull of the mesh triangles that fall in it, so flat surfaces (a counter
/// top) stay where the mesh has them.
pub fn decomposition_parameters() -> VHACDParameters {
    VHACDParameters {
        resolution: 64,
        concavity: 0.005,
        max_convex_hulls: 64,
        fill_mode: FillMode::FloodFill {
            detect_cavities: false,
        },
        ..VHACDParameters::default()
    }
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
    /// The union of convex parts, each the convex hull of its vertices (a
    /// mesh's convex decomposition, as [`convex_parts`] computes it). Every
    /// collision mode keeps it as it is.
    ConvexParts(Vec<MeshData>),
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
    /// `convex hull (N vertices)`, `triangle mesh (N triangles)` or
    /// `N convex parts`.
    pub fn describe(&self) -> String {
        if let Some(c) = self.shape.as_compound() {
            return format!("{} convex parts", c.shapes().len());
        }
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
            Geometry::ConvexParts(parts) => parts_shape(parts).map_err(bad)?,
        };
        let local_aabb = shape.compute_local_aabb();
        Ok(Shape {
            shape,
            offset,
            local_aabb,
        })
    }
}

/// Checks that `mesh` has triangles, finite vertices and valid indices, and
/// returns its vertices as parry points.
fn checked_points(mesh: &MeshData) -> Result<Vec<Vector>, String> {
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
    Ok(mesh
        .vertices
        .iter()
        .map(|v| Vector::new(v[0], v[1], v[2]))
        .collect())
}

const DEGENERATE_HULL: &str = "its convex hull is degenerate (all vertices on a plane or a line?)";

fn mesh_shape(mesh: &MeshData, mode: CollisionMode) -> Result<SharedShape, String> {
    let points = checked_points(mesh)?;
    match mode {
        CollisionMode::Convex => {
            SharedShape::convex_hull(&points).ok_or_else(|| DEGENERATE_HULL.to_string())
        }
        CollisionMode::Decomposition => parts_shape(&convex_parts(mesh)?),
        CollisionMode::Mesh => SharedShape::trimesh(points, mesh.triangles.clone())
            .map_err(|e| format!("not a valid triangle mesh: {e}")),
    }
}

/// The convex decomposition of `mesh` with [`decomposition_parameters`]:
/// each part is the exact convex hull of the mesh triangles in one V-HACD
/// cell, as vertices and triangles. A mesh that is already convex (closed,
/// and filling its hull to within 1%) is one part, itself; so is a mesh
/// with no volume (all vertices on a plane), whose hull [`Shape::new`]
/// refuses as degenerate.
///
/// ```
/// use prospect_world::MeshData;
/// use prospect_world::shape::convex_parts;
/// // A tetrahedron is convex: one part.
/// let tet = MeshData {
///     vertices: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
///     triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
/// };
/// assert_eq!(convex_parts(&tet)?.len(), 1);
/// # Ok::<(), String>(())
/// ```
pub fn convex_parts(mesh: &MeshData) -> Result<Vec<MeshData>, String> {
    let points = checked_points(mesh)?;
    let aabb = Aabb::from_points(points.iter().copied());
    let extents = aabb.extents();
    // V-HACD voxelizes the bounding box: a flat mesh has no volume to cut.
    if extents.min_element() <= f32::EPSILON * extents.max_element().max(1.0) {
        return Ok(vec![mesh.clone()]);
    }
    // V-HACD measures concavity on voxels, so it cuts even a convex mesh
    // into staircase-shaped parts: a mesh that is already convex is one.
    if is_convex(&points, &mesh.triangles) {
        return Ok(vec![mesh.clone()]);
    }
    let decomposition =
        VHACD::decompose(&decomposition_parameters(), &points, &mesh.triangles, true);
    let parts: Vec<MeshData> = decomposition
        .compute_exact_convex_hulls(&points, &mesh.triangles)
        .into_iter()
        .filter(|(v, t)| v.len() >= 4 && !t.is_empty())
        .map(|(v, t)| MeshData {
            vertices: v.iter().map(|p| [p.x, p.y, p.z]).collect(),
            triangles: t,
        })
        .collect();
    if parts.is_empty() {
        // V-HACD found no voxel part (a mesh thinner than a voxel): keep
        // the whole mesh as one part.
        return Ok(vec![mesh.clone()]);
    }
    Ok(parts)
}

/// The volume enclosed by `triangles` as seen from `reference`: the sum of
/// the signed volumes of the tetrahedra from `reference` to each triangle.
/// For a closed, consistently oriented mesh it is the mesh's volume, from
/// any reference point.
fn enclosed_volume(points: &[Vector], triangles: &[[u32; 3]], reference: [f64; 3]) -> f64 {
    let at = |i: u32| {
        let p = points[i as usize];
        nalgebra::Vector3::new(
            f64::from(p.x) - reference[0],
            f64::from(p.y) - reference[1],
            f64::from(p.z) - reference[2],
        )
    };
    triangles
        .iter()
        .map(|&[a, b, c]| at(a).dot(&at(b).cross(&at(c))) / 6.0)
        .sum()
}

/// Whether the mesh `points`, `triangles` (indices checked) is convex:
/// closed (its enclosed volume is the same from two reference points) and
/// filling its convex hull to within 1%.
fn is_convex(points: &[Vector], triangles: &[[u32; 3]]) -> bool {
    let Ok((hull_points, hull_triangles)) = parry3d::transformation::try_convex_hull(points) else {
        return false;
    };
    let hull = enclosed_volume(&hull_points, &hull_triangles, [0.0; 3]).abs();
    if hull.is_nan() || hull <= 0.0 {
        return false;
    }
    let aabb = Aabb::from_points(points.iter().copied());
    let far = [
        f64::from(aabb.maxs.x),
        f64::from(aabb.maxs.y),
        f64::from(aabb.maxs.z),
    ];
    let from_origin = enclosed_volume(points, triangles, [0.0; 3]);
    let from_corner = enclosed_volume(points, triangles, far);
    (from_origin - from_corner).abs() <= 1e-3 * hull && from_origin.abs() >= 0.99 * hull
}

/// The union of the convex hulls of `parts` (the part itself when there
/// is one). Degenerate parts (flat slivers) are left out; all of them
/// degenerate is an error.
fn parts_shape(parts: &[MeshData]) -> Result<SharedShape, String> {
    let mut shapes = Vec::with_capacity(parts.len());
    for part in parts {
        let points = checked_points(part)?;
        if let Some(hull) = SharedShape::convex_hull(&points) {
            shapes.push((Pose::IDENTITY, hull));
        }
    }
    match shapes.len() {
        0 => Err(DEGENERATE_HULL.to_string()),
        1 => Ok(shapes.swap_remove(0).1),
        _ => Ok(SharedShape::compound(shapes)),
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

    /// A unit cube's mesh, without its top face when `open`.
    fn cube(open: bool) -> MeshData {
        let vertices = (0..8)
            .map(|k| [(k & 1) as f32, ((k >> 1) & 1) as f32, ((k >> 2) & 1) as f32])
            .collect();
        let quads: &[[u32; 4]] = &[
            [0, 2, 3, 1],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
            [4, 5, 7, 6], // the top
        ];
        let quads = if open { &quads[..5] } else { quads };
        let triangles = quads
            .iter()
            .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
            .collect();
        MeshData {
            vertices,
            triangles,
        }
    }

    #[test]
    fn convex_meshes_stay_one_part() {
        let closed = cube(false);
        let points = checked_points(&closed).unwrap();
        assert!(is_convex(&points, &closed.triangles));
        assert_eq!(convex_parts(&closed).unwrap(), vec![closed.clone()]);
        // Without its top the cube encloses nothing: V-HACD decides.
        let open = cube(true);
        let points = checked_points(&open).unwrap();
        assert!(!is_convex(&points, &open.triangles));
        // An L of three unit cubes (two side by side, one on the first) is
        // closed but fills only 3/4 of its hull.
        let mut l = MeshData::default();
        for offset in [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]] {
            let base = l.vertices.len() as u32;
            let c = cube(false);
            l.vertices.extend(
                c.vertices
                    .iter()
                    .map(|v| [v[0] + offset[0], v[1] + offset[1], v[2] + offset[2]]),
            );
            l.triangles
                .extend(c.triangles.iter().map(|t| t.map(|i| i + base)));
        }
        let points = checked_points(&l).unwrap();
        assert!(!is_convex(&points, &l.triangles));
        assert!(convex_parts(&l).unwrap().len() >= 2);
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

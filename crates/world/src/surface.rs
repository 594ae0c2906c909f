//! Support surfaces: regions of the environment where objects can stand.
//!
//! A surface is the top face of an environment link, computed from its
//! collision geometry in world coordinates: the highest points of its shapes
//! (box corners, cylinder rims, hull, convex part or mesh vertices) within
//! [`TOP_TOLERANCE`] of the top, bounded by a rectangle aligned with the
//! link's yaw. Links whose top face is smaller than [`MIN_AREA`] or narrower
//! than [`MIN_WIDTH`] (posts, panels, handles, tilted parts) have no surface. A surface is named after its link.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d::shape::{Compound, ConvexPolyhedron, Cuboid, Cylinder, TriMesh};

use crate::convert::na_from_vec;
use crate::environment::EnvShape;

/// Points this close (metres) below a link's highest point form its top face.
pub const TOP_TOLERANCE: f64 = 0.01;

/// The smallest top face (m²) that counts as a support surface.
pub const MIN_AREA: f64 = 0.01;

/// The narrowest top face (metres, either side) that counts as a support
/// surface (panels and handles are narrower).
pub const MIN_WIDTH: f64 = 0.08;

/// A horizontal rectangle at height `z` on which objects can stand.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportSurface {
    /// The surface's name (its environment link's name).
    pub name: String,
    /// The environment link's index.
    pub link: usize,
    /// Height of the surface in the world (metres).
    pub z: f64,
    /// Centre of the rectangle (world x, y).
    pub center: [f64; 2],
    /// Half side lengths along the rectangle's own axes.
    pub half_extents: [f64; 2],
    /// Orientation of the rectangle's first axis (radians about world z).
    pub yaw: f64,
}

impl SupportSurface {
    /// Whether world point `(x, y)` lies on the surface at least `margin`
    /// metres inside its edges.
    pub fn contains(&self, x: f64, y: f64, margin: f64) -> bool {
        let [u, v] = self.local(x, y);
        u.abs() <= self.half_extents[0] - margin && v.abs() <= self.half_extents[1] - margin
    }

    /// World `(x, y)` in the rectangle's axes, relative to its centre.
    pub fn local(&self, x: f64, y: f64) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        let (dx, dy) = (x - self.center[0], y - self.center[1]);
        [c * dx + s * dy, -s * dx + c * dy]
    }

    /// The world point at rectangle coordinates `(u, v)` (relative to the
    /// centre), at the surface's height.
    pub fn point(&self, u: f64, v: f64) -> [f64; 3] {
        let (s, c) = self.yaw.sin_cos();
        [
            self.center[0] + c * u - s * v,
            self.center[1] + s * u + c * v,
            self.z,
        ]
    }

    /// The area in m².
    pub fn area(&self) -> f64 {
        4.0 * self.half_extents[0] * self.half_extents[1]
    }
}

/// The support surfaces of an environment whose links are posed at
/// `link_poses` and whose shapes are `shapes`.
pub(crate) fn compute_surfaces(
    link_names: &[String],
    link_poses: &[Isometry3<f64>],
    shapes: &[EnvShape],
) -> Vec<SupportSurface> {
    let mut points: Vec<Vec<Point3<f64>>> = vec![Vec::new(); link_names.len()];
    for s in shapes {
        let Some(out) = points.get_mut(s.link as usize) else {
            continue;
        };
        top_candidates(s, out);
    }
    let mut surfaces = Vec::new();
    for (i, pts) in points.iter().enumerate() {
        let (Some(name), Some(pose)) = (link_names.get(i), link_poses.get(i)) else {
            continue;
        };
        if pts.is_empty() {
            continue;
        }
        let zmax = pts.iter().map(|p| p.z).fold(f64::NEG_INFINITY, f64::max);
        let x_axis = pose.rotation * Vector3::x();
        let yaw = x_axis.y.atan2(x_axis.x);
        let (s, c) = yaw.sin_cos();
        let (mut umin, mut umax, mut vmin, mut vmax) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for p in pts.iter().filter(|p| p.z >= zmax - TOP_TOLERANCE) {
            let (u, v) = (c * p.x + s * p.y, -s * p.x + c * p.y);
            umin = umin.min(u);
            umax = umax.max(u);
            vmin = vmin.min(v);
            vmax = vmax.max(v);
        }
        let (hu, hv) = ((umax - umin) / 2.0, (vmax - vmin) / 2.0);
        if !(4.0 * hu * hv >= MIN_AREA && 2.0 * hu.min(hv) >= MIN_WIDTH) {
            continue;
        }
        let (cu, cv) = ((umax + umin) / 2.0, (vmax + vmin) / 2.0);
        surfaces.push(SupportSurface {
            name: name.clone(),
            link: i,
            z: zmax,
            center: [c * cu - s * cv, s * cu + c * cv],
            half_extents: [hu, hv],
            yaw,
        });
    }
    surfaces
}

/// World points of a shape among which its top face lies.
fn top_candidates(s: &EnvShape, out: &mut Vec<Point3<f64>>) {
    let mut push = |p: Vector3<f64>| out.push(s.iso * Point3::from(p));
    let shape = s.shape.as_ref();
    if let Some(c) = shape.as_shape::<Cuboid>() {
        let h = na_from_vec(c.half_extents);
        for k in 0..8 {
            let sx = if k & 1 == 0 { -1.0 } else { 1.0 };
            let sy = if k & 2 == 0 { -1.0 } else { 1.0 };
            let sz = if k & 4 == 0 { -1.0 } else { 1.0 };
            push(Vector3::new(sx * h.x, sy * h.y, sz * h.z));
        }
    } else if let Some(c) = shape.as_shape::<Cylinder>() {
        let (r, h) = (f64::from(c.radius), f64::from(c.half_height));
        for k in 0..32 {
            let a = k as f64 * std::f64::consts::TAU / 32.0;
            for y in [-h, h] {
                push(Vector3::new(r * a.cos(), y, r * a.sin()));
            }
        }
    } else if let Some(c) = shape.as_shape::<ConvexPolyhedron>() {
        c.points().iter().for_each(|p| push(na_from_vec(*p)));
    } else if let Some(m) = shape.as_shape::<TriMesh>() {
        m.vertices().iter().for_each(|p| push(na_from_vec(*p)));
    } else if let Some(c) = shape.as_shape::<Compound>() {
        // A convex decomposition: its parts are convex hulls.
        for (pose, part) in c.shapes() {
            if let Some(h) = part.as_shape::<ConvexPolyhedron>() {
                h.points()
                    .iter()
                    .for_each(|p| push(na_from_vec(pose.transform_point(*p))));
            }
        }
    }
    // Balls and other shapes have no flat top.
}

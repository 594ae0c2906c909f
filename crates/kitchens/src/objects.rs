//! The objects a generated kitchen holds, the grasps their shapes allow a
//! robot's gripper, and where they stand and go.

use std::f64::consts::PI;

use prospect_fetch_deliver::grasping::Grasping;
use prospect_fetch_deliver::random::Rng;
use prospect_world::Geometry;

use crate::geometry::{Edge, Rect, mm};
use crate::layout::{Layout, Surface, SurfaceKind};

/// The object models, embedded: `assets/objects/*.urdf` (name, file text).
pub const MODELS: &[(&str, &str)] = &[
    ("milk", include_str!("../../../assets/objects/milk.urdf")),
    ("cup", include_str!("../../../assets/objects/cup.urdf")),
    (
        "breakfast_cereal",
        include_str!("../../../assets/objects/breakfast_cereal.urdf"),
    ),
    ("bowl", include_str!("../../../assets/objects/bowl.urdf")),
    ("spoon", include_str!("../../../assets/objects/spoon.urdf")),
    ("plate", include_str!("../../../assets/objects/plate.urdf")),
    (
        "bottle",
        include_str!("../../../assets/objects/bottle.urdf"),
    ),
];

/// Objects stand at least this far apart (metres), and as far inside the
/// edges of their surface.
pub const MIN_GAP: f64 = 0.02;

/// The shape of an object model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A box of these side lengths (x, y, z).
    Box([f64; 3]),
    /// An upright cylinder.
    Cylinder {
        /// Its radius.
        radius: f64,
        /// Its height.
        height: f64,
    },
}

impl Shape {
    /// The shape of a model's first collision geometry, if it is a box or
    /// a cylinder.
    pub fn of(geometry: &Geometry) -> Option<Shape> {
        match geometry {
            Geometry::Box { size } => Some(Shape::Box(*size)),
            Geometry::Cylinder { radius, length } => Some(Shape::Cylinder {
                radius: *radius,
                height: *length,
            }),
            _ => None,
        }
    }

    /// Its bounding box (x, y, z).
    pub fn size(&self) -> [f64; 3] {
        match *self {
            Shape::Box(s) => s,
            Shape::Cylinder { radius, height } => [2.0 * radius, 2.0 * radius, height],
        }
    }

    /// Half its footprint's extent along world x and y when turned by `yaw`.
    pub fn half_extents(&self, yaw: f64) -> [f64; 2] {
        match *self {
            Shape::Box([a, b, _]) => {
                let (s, c) = yaw.sin_cos();
                let (s, c) = (s.abs(), c.abs());
                [(c * a + s * b) / 2.0, (s * a + c * b) / 2.0]
            }
            Shape::Cylinder { radius, .. } => [radius, radius],
        }
    }

    /// The radius of a circle about its centre that holds its footprint.
    pub fn footprint_radius(&self) -> f64 {
        match *self {
            Shape::Box([a, b, _]) => a.hypot(b) / 2.0,
            Shape::Cylinder { radius, .. } => radius,
        }
    }
}

/// An object model the generator may place.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Its name (and type), e.g. `milk`.
    pub name: String,
    /// Its shape.
    pub shape: Shape,
    /// How the robot's gripper takes it.
    pub grasping: Grasping,
}

/// How hard a placement is meant to be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placement {
    /// Near the front edge, anywhere along the counter.
    Easy,
    /// Deep on the counter, far from its front edge.
    Deep,
    /// Close to an end that meets a wall or a tall cabinet.
    NearWall,
    /// Close to the sink.
    BesideSink,
    /// A target on a table, an island or a counter.
    Target,
}

impl Placement {
    /// The word the scene file's comments use.
    pub fn as_str(self) -> &'static str {
        match self {
            Placement::Easy => "near the front edge",
            Placement::Deep => "deep on the counter",
            Placement::NearWall => "near a wall",
            Placement::BesideSink => "beside the sink",
            Placement::Target => "target",
        }
    }
}

/// Where an object stands: on `surface` (an index into the layout's
/// surfaces) at `xy` turned by `yaw`.
#[derive(Debug, Clone, PartialEq)]
pub struct Spot {
    /// The surface's index in [`Layout::surfaces`].
    pub surface: usize,
    /// The object's centre on the floor plan.
    pub xy: [f64; 2],
    /// Its yaw.
    pub yaw: f64,
    /// Its depth from the edge the robot reaches over.
    pub depth: f64,
    /// What kind of placement it is.
    pub placement: Placement,
}

/// One transport: an object, where it stands, where it goes.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// The object's unique name.
    pub name: String,
    /// Its model.
    pub model: Model,
    /// Where it stands.
    pub start: Spot,
    /// Where it goes.
    pub target: Spot,
}

struct Placed {
    xy: [f64; 2],
    radius: f64,
}

/// Draws the objects (3 to 6 of `models`) and their targets in `layout`, or
/// says why this draw has none.
pub(crate) fn place(rng: &mut Rng, layout: &Layout, models: &[Model]) -> Result<Vec<Item>, String> {
    let counters: Vec<usize> = (0..layout.surfaces.len())
        .filter(|&i| layout.surfaces[i].kind == SurfaceKind::Counter)
        .collect();
    if counters.is_empty() {
        return Err("no counter surface".into());
    }
    // One or two counters hold the objects, one beside a sink when there is one.
    let mut sources = Vec::new();
    let by_sink: Vec<usize> = counters
        .iter()
        .copied()
        .filter(|&i| layout.surfaces[i].sink_end.is_some())
        .collect();
    if !by_sink.is_empty() && rng.chance(0.7) {
        sources.push(by_sink[rng.index(by_sink.len())]);
    } else {
        sources.push(counters[rng.index(counters.len())]);
    }
    if counters.len() > 2 && rng.chance(0.4) {
        let others: Vec<usize> = counters
            .iter()
            .copied()
            .filter(|i| !sources.contains(i))
            .collect();
        sources.push(others[rng.index(others.len())]);
    }
    let targets: Vec<usize> = (0..layout.surfaces.len())
        .filter(|i| !sources.contains(i))
        .collect();
    if targets.is_empty() {
        return Err("no surface for the targets".into());
    }
    let count = (3 + rng.index(4)).min(models.len());
    let mut order: Vec<usize> = (0..models.len()).collect();
    rng.shuffle(&mut order);
    let mut placed: Vec<Placed> = Vec::new();
    let mut goals: Vec<Placed> = Vec::new();
    let mut items = Vec::new();
    for &m in order.iter().take(count) {
        let model = &models[m];
        let start = (0..40)
            .find_map(|_| {
                let s = sources[rng.index(sources.len())];
                let placement = match rng.index(6) {
                    0 | 1 => Placement::Easy,
                    2 => Placement::Deep,
                    3 => Placement::NearWall,
                    _ => Placement::BesideSink,
                };
                spot(rng, layout, s, &model.shape, placement, &placed)
            })
            .ok_or_else(|| format!("no free spot for the {} on the counters", model.name))?;
        let target = (0..40)
            .find_map(|_| {
                let s = targets[rng.index(targets.len())];
                spot(rng, layout, s, &model.shape, Placement::Target, &goals)
            })
            .ok_or_else(|| format!("no free spot for the {}'s target", model.name))?;
        let radius = model.shape.footprint_radius();
        placed.push(Placed {
            xy: start.xy,
            radius,
        });
        goals.push(Placed {
            xy: target.xy,
            radius,
        });
        items.push(Item {
            name: model.name.clone(),
            model: model.clone(),
            start,
            target,
        });
    }
    Ok(items)
}

/// A spot on surface `s` for `shape` of the kind `placement`, at least
/// [`MIN_GAP`] from `others` and inside the surface's edges; `None` when
/// this draw does not give one.
fn spot(
    rng: &mut Rng,
    layout: &Layout,
    s: usize,
    shape: &Shape,
    placement: Placement,
    others: &[Placed],
) -> Option<Spot> {
    let surface: &Surface = &layout.surfaces[s];
    let edge = surface.approach[rng.index(surface.approach.len())];
    let yaw = (rng.uniform(-PI, PI) * 1e4).round() / 1e4;
    let [hx, hy] = shape.half_extents(yaw);
    let (half_lateral, half_depth) = if edge.along_x() { (hx, hy) } else { (hy, hx) };
    let (length, extent) = edge.extents(&surface.rect);
    let (dmin, dmax) = (half_depth + MIN_GAP, extent - half_depth - MIN_GAP);
    let (lmin, lmax) = (half_lateral + MIN_GAP, length - half_lateral - MIN_GAP);
    if dmin > dmax || lmin > lmax {
        return None;
    }
    let draw = |rng: &mut Rng, lo: f64, hi: f64| mm(rng.uniform(lo, hi.max(lo)));
    let (depth, lateral) = match placement {
        Placement::Easy => (
            draw(rng, dmin.max(0.06), dmax.min(0.25)),
            draw(rng, lmin, lmax),
        ),
        Placement::Deep => (
            draw(rng, dmin.max(0.3), dmax.min(0.42)),
            draw(rng, lmin, lmax),
        ),
        Placement::Target => (
            draw(rng, dmin.max(0.06), dmax.min(0.35)),
            draw(rng, lmin, lmax),
        ),
        Placement::NearWall | Placement::BesideSink => {
            let end = if placement == Placement::NearWall {
                let ends = &surface.wall_ends;
                if ends.is_empty() {
                    return None;
                }
                ends[rng.index(ends.len())]
            } else {
                surface.sink_end?
            };
            let off = draw(rng, lmin, lmin + 0.1).min(lmax);
            let low = matches!(end, Edge::XMin | Edge::YMin);
            let lateral = if low { off } else { mm(length - off) };
            (draw(rng, dmin.max(0.06), dmax.min(0.3)), lateral)
        }
    };
    if depth < dmin - 1e-9 || depth > dmax + 1e-9 || lateral < lmin - 1e-9 || lateral > lmax + 1e-9
    {
        return None;
    }
    let [x, y] = edge.point(&surface.rect, depth, lateral);
    let xy = [mm(x), mm(y)];
    let footprint = Rect::new(xy[0] - hx, xy[1] - hy, xy[0] + hx, xy[1] + hy);
    if !surface.rect.grown(-MIN_GAP).contains(&footprint, 1e-6) {
        return None;
    }
    let radius = shape.footprint_radius();
    let clear = others.iter().all(|o| {
        let d = (o.xy[0] - xy[0]).hypot(o.xy[1] - xy[1]);
        d >= o.radius + radius + MIN_GAP
    });
    clear.then_some(Spot {
        surface: s,
        xy,
        yaw,
        depth,
        placement,
    })
}

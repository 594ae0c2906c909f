//! The furniture of a generated kitchen: a closed rectangular room, runs of
//! counters and tall cabinets along its walls (some counters with a sink),
//! and free-standing islands and tables, with every passage between them at
//! least [`Layout::passage`] wide.
//!
//! Everything is an axis-aligned box. Each support surface is a link of one
//! box whose top face is where objects stand; parts that must not become
//! support surfaces (sink rims, table legs) are narrower than
//! [`prospect_world::surface::MIN_WIDTH`].

use prospect_fetch_deliver::random::Rng;

use crate::geometry::{Cuboid, Edge, Rect, mm};

/// Wall height and thickness (metres).
const WALL_HEIGHT: f64 = 2.5;
const WALL_THICKNESS: f64 = 0.15;
/// The rims of a sink in front of and behind its basin (metres): narrower
/// than a support surface.
const SINK_FRONT_RIM: f64 = 0.06;
const SINK_BACK_RIM: f64 = 0.07;
/// Table legs (square, metres): narrower than a support surface.
const LEG: f64 = 0.05;
/// Counter segments shorter than this (metres) are not support surfaces
/// objects or targets go on.
const MIN_SEGMENT: f64 = 0.35;

/// What a support surface belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceKind {
    /// A counter along a wall.
    Counter,
    /// A free-standing kitchen island.
    Island,
    /// A table.
    Table,
}

impl SurfaceKind {
    /// The word the scene file's comments use.
    pub fn as_str(self) -> &'static str {
        match self {
            SurfaceKind::Counter => "counter",
            SurfaceKind::Island => "island",
            SurfaceKind::Table => "table",
        }
    }
}

/// A support surface: the top face of one box link.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// The link's name.
    pub link: String,
    /// What it belongs to.
    pub kind: SurfaceKind,
    /// Its top face.
    pub rect: Rect,
    /// The height of its top face.
    pub z: f64,
    /// The sides the robot can stand at (a counter's front; every side of
    /// an island or a table).
    pub approach: Vec<Edge>,
    /// The ends that meet a wall or a tall cabinet.
    pub wall_ends: Vec<Edge>,
    /// The end that meets a sink, if one does.
    pub sink_end: Option<Edge>,
}

/// One link of the environment: one or more boxes.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The link's name.
    pub link: String,
    /// What it is, for the URDF's comment.
    pub comment: String,
    /// Its boxes.
    pub boxes: Vec<Cuboid>,
}

/// A generated kitchen.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The room's inside: x from 0 to `size[0]`, y from 0 to `size[1]`.
    pub size: [f64; 2],
    /// The links, walls first.
    pub parts: Vec<Part>,
    /// The support surfaces (a subset of the links).
    pub surfaces: Vec<Surface>,
    /// The floor footprint of each piece of furniture (walls excluded):
    /// what passages are measured between.
    pub footprints: Vec<Rect>,
    /// The narrowest passage allowed (metres).
    pub passage: f64,
}

/// A wall of the room, as a frame for what stands along it: `t` runs along
/// the wall, `n` from the wall into the room.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Wall {
    North,
    South,
    East,
    West,
}

impl Wall {
    fn name(self) -> &'static str {
        match self {
            Wall::North => "north",
            Wall::South => "south",
            Wall::East => "east",
            Wall::West => "west",
        }
    }

    fn length(self, size: [f64; 2]) -> f64 {
        match self {
            Wall::North | Wall::South => size[0],
            Wall::East | Wall::West => size[1],
        }
    }

    /// The world rectangle of `t0..t1` along the wall, `n0..n1` from it.
    fn rect(self, size: [f64; 2], t0: f64, t1: f64, n0: f64, n1: f64) -> Rect {
        let [w, d] = size;
        match self {
            Wall::North => Rect::new(t0, d - n1, t1, d - n0),
            Wall::South => Rect::new(t0, n0, t1, n1),
            Wall::East => Rect::new(w - n1, t0, w - n0, t1),
            Wall::West => Rect::new(n0, t0, n1, t1),
        }
    }

    /// The side of things along the wall that faces the room.
    fn front(self) -> Edge {
        match self {
            Wall::North => Edge::YMin,
            Wall::South => Edge::YMax,
            Wall::East => Edge::XMin,
            Wall::West => Edge::XMax,
        }
    }

    /// The sides at low and high `t`.
    fn ends(self) -> (Edge, Edge) {
        match self {
            Wall::North | Wall::South => (Edge::XMin, Edge::XMax),
            Wall::East | Wall::West => (Edge::YMin, Edge::YMax),
        }
    }
}

/// What stands along a wall, in the wall's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
enum WallItem {
    Tall {
        t0: f64,
        t1: f64,
        depth: f64,
        height: f64,
    },
    Counter {
        t0: f64,
        t1: f64,
        depth: f64,
        height: f64,
        /// Whether its low and high ends meet a wall or a cabinet.
        blocked: (bool, bool),
        /// Start and width of the sink.
        sink: Option<(f64, f64, f64)>,
    },
}

impl WallItem {
    fn span(&self) -> (f64, f64, f64) {
        match *self {
            WallItem::Tall { t0, t1, depth, .. } | WallItem::Counter { t0, t1, depth, .. } => {
                (t0, t1, depth)
            }
        }
    }
}

/// Builds kitchens; `passage` is the narrowest passage, `start_clearance`
/// how far the robot's start must be from every piece of furniture.
#[derive(Debug)]
pub(crate) struct Builder<'a> {
    rng: &'a mut Rng,
    passage: f64,
    size: [f64; 2],
    parts: Vec<Part>,
    surfaces: Vec<Surface>,
    footprints: Vec<Rect>,
    counters: usize,
}

impl<'a> Builder<'a> {
    pub(crate) fn new(rng: &'a mut Rng, passage: f64) -> Builder<'a> {
        Builder {
            rng,
            passage,
            size: [0.0, 0.0],
            parts: Vec::new(),
            surfaces: Vec::new(),
            footprints: Vec::new(),
            counters: 0,
        }
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        mm(self.rng.uniform(lo, hi.max(lo)))
    }

    /// A kitchen, or why this draw gives none.
    pub(crate) fn build(mut self) -> Result<Layout, String> {
        let size = [self.uniform(4.0, 6.5), self.uniform(3.6, 5.5)];
        self.size = size;
        self.walls();
        // Which walls have furniture: at least one, and the counters with
        // the objects on one of them.
        let mut walls = [Wall::North, Wall::East, Wall::South, Wall::West];
        self.rng.shuffle(&mut walls);
        let used: Vec<bool> = (0..4).map(|i| i == 0 || self.rng.chance(0.55)).collect();
        let is_used = |w: Wall| walls.iter().zip(&used).any(|(x, u)| *x == w && *u);
        // North and south walls first, over their whole length; east and
        // west between them.
        let mut corner = [[CornerUse::Free; 2]; 2]; // [north, south][low x, high x]
        for (k, wall) in [Wall::North, Wall::South].into_iter().enumerate() {
            if !is_used(wall) {
                continue;
            }
            let items = self.wall_items(0.0, wall.length(size), (true, true));
            corner[k] = corner_use(&items, wall.length(size));
            self.add_wall_items(wall, &items);
        }
        for (k, wall) in [Wall::West, Wall::East].into_iter().enumerate() {
            if !is_used(wall) {
                continue;
            }
            // West is at low x (index 0 of the corners), east at high x.
            let south = corner[1][k];
            let north = corner[0][k];
            let (mut a, mut b) = (0.0, wall.length(size));
            let (mut blocked_a, mut blocked_b) = (true, true);
            match south {
                CornerUse::Free => {}
                CornerUse::Touching(depth) => a = depth,
                CornerUse::Near(depth) => {
                    a = depth + self.passage;
                    blocked_a = false;
                }
            }
            match north {
                CornerUse::Free => {}
                CornerUse::Touching(depth) => b -= depth,
                CornerUse::Near(depth) => {
                    b -= depth + self.passage;
                    blocked_b = false;
                }
            }
            let items = self.wall_items(a, b, (blocked_a, blocked_b));
            self.add_wall_items(wall, &items);
        }
        if self.counters == 0 {
            return Err("no counter along the walls".into());
        }
        // Free-standing furniture.
        if self.rng.chance(0.6) {
            self.island();
        }
        if self.rng.chance(0.85) {
            self.table();
        }
        let layout = Layout {
            size,
            parts: self.parts,
            surfaces: self.surfaces,
            footprints: self.footprints,
            passage: self.passage,
        };
        if let Some(gap) = layout.narrowest_gap()
            && gap < layout.passage
        {
            return Err(format!(
                "a passage {gap:.3} m wide (at least {:.3} m needed)",
                layout.passage
            ));
        }
        Ok(layout)
    }

    fn walls(&mut self) {
        let [w, d] = self.size;
        let t = WALL_THICKNESS;
        for (name, rect) in [
            ("wall_north", Rect::new(-t, d, w + t, d + t)),
            ("wall_south", Rect::new(-t, -t, w + t, 0.0)),
            ("wall_east", Rect::new(w, 0.0, w + t, d)),
            ("wall_west", Rect::new(-t, 0.0, 0.0, d)),
        ] {
            self.parts.push(Part {
                link: name.into(),
                comment: format!("wall, {WALL_HEIGHT} m high, {t} m thick"),
                boxes: vec![Cuboid::new(rect, 0.0, WALL_HEIGHT)],
            });
        }
    }

    /// Tall cabinets and counters along a wall between `a` and `b`; the
    /// ends of that interval meet a wall or a counter when `blocked` says so.
    fn wall_items(&mut self, a: f64, b: f64, blocked: (bool, bool)) -> Vec<WallItem> {
        let mut items = Vec::new();
        if b - a < 1.0 {
            return items;
        }
        let mut t = a;
        let mut low_blocked = blocked.0;
        if b - a > 2.6 && self.rng.chance(0.25) {
            t = self.uniform(a + self.passage, a + self.passage + 0.5);
            low_blocked = false;
        }
        let depth = self.uniform(0.58, 0.65);
        let height = self.uniform(0.85, 0.92);
        if b - t > 1.8 && self.rng.chance(0.35) {
            let w = self.uniform(0.6, 0.9);
            items.push(WallItem::Tall {
                t0: t,
                t1: mm(t + w),
                depth,
                height: self.uniform(1.9, 2.2),
            });
            t = mm(t + w);
            low_blocked = true;
        }
        let tall_end = b - t > 1.8 && self.rng.chance(0.3);
        let end_width = if tall_end {
            self.uniform(0.6, 0.9)
        } else {
            0.0
        };
        let room = mm(b - end_width) - t;
        if room < 0.8 {
            return items;
        }
        let mut length = self.uniform(room.min(1.2), room);
        let gap = room - length;
        if gap < self.passage {
            length = room;
        }
        let t1 = mm(t + length);
        let high_blocked = if t1 >= mm(b - end_width) - 1e-9 {
            tall_end || blocked.1
        } else {
            false
        };
        let sink = if length >= 1.3 && self.rng.chance(0.65) {
            let width = self.uniform(0.45, 0.6);
            let start = self.uniform(t + 0.3, t1 - width - 0.4);
            Some((start, width, self.uniform(0.16, 0.22)))
        } else {
            None
        };
        items.push(WallItem::Counter {
            t0: t,
            t1,
            depth,
            height,
            blocked: (low_blocked, high_blocked),
            sink,
        });
        if tall_end {
            items.push(WallItem::Tall {
                t0: mm(b - end_width),
                t1: mm(b),
                depth,
                height: self.uniform(1.9, 2.2),
            });
        }
        items
    }

    fn add_wall_items(&mut self, wall: Wall, items: &[WallItem]) {
        let size = self.size;
        let (low_end, high_end) = wall.ends();
        for item in items {
            let (t0, t1, depth) = item.span();
            self.footprints.push(wall.rect(size, t0, t1, 0.0, depth));
            match *item {
                WallItem::Tall { height, .. } => {
                    let k = self.parts.len();
                    self.parts.push(Part {
                        link: format!("tall_cabinet_{}_{k}", wall.name()),
                        comment: format!(
                            "tall cabinet along the {} wall, {height:.2} m high",
                            wall.name()
                        ),
                        boxes: vec![Cuboid::new(
                            wall.rect(size, t0, t1, 0.0, depth),
                            0.0,
                            height,
                        )],
                    });
                }
                WallItem::Counter {
                    height,
                    blocked,
                    sink,
                    ..
                } => {
                    self.counters += 1;
                    let name = format!("counter_{}", self.counters);
                    let mut segments = Vec::new();
                    match sink {
                        None => segments.push((
                            t0,
                            t1,
                            blocked.0.then_some(low_end),
                            blocked.1.then_some(high_end),
                            None,
                        )),
                        Some((start, width, basin)) => {
                            let end = mm(start + width);
                            segments.push((
                                t0,
                                start,
                                blocked.0.then_some(low_end),
                                None,
                                Some(high_end),
                            ));
                            segments.push((
                                end,
                                t1,
                                None,
                                blocked.1.then_some(high_end),
                                Some(low_end),
                            ));
                            let bottom = mm(height - basin);
                            let boxes = [
                                (
                                    "cabinet",
                                    Cuboid::new(
                                        wall.rect(size, start, end, 0.0, depth),
                                        0.0,
                                        bottom,
                                    ),
                                ),
                                (
                                    "back_rim",
                                    Cuboid::new(
                                        wall.rect(size, start, end, 0.0, SINK_BACK_RIM),
                                        bottom,
                                        height,
                                    ),
                                ),
                                (
                                    "front_rim",
                                    Cuboid::new(
                                        wall.rect(
                                            size,
                                            start,
                                            end,
                                            mm(depth - SINK_FRONT_RIM),
                                            depth,
                                        ),
                                        bottom,
                                        height,
                                    ),
                                ),
                            ];
                            for (what, b) in boxes {
                                self.parts.push(Part {
                                    link: format!("{name}_sink_{what}"),
                                    comment: format!("sink of {name}: {what} (the basin, {basin:.2} m deep, is the space between the rims, the counter on either side and the cabinet below)"),
                                    boxes: vec![b],
                                });
                            }
                        }
                    }
                    for (i, (a, b, wall_low, wall_high, sink_end)) in
                        segments.into_iter().enumerate()
                    {
                        let link = if sink.is_some() {
                            format!("{name}_{}", ["left", "right"][i.min(1)])
                        } else {
                            name.clone()
                        };
                        let rect = wall.rect(size, a, b, 0.0, depth);
                        self.parts.push(Part {
                            link: link.clone(),
                            comment: format!(
                                "counter along the {} wall, top at {height:.3} m{}",
                                wall.name(),
                                if sink.is_some() {
                                    ", beside its sink"
                                } else {
                                    ""
                                }
                            ),
                            boxes: vec![Cuboid::new(rect, 0.0, height)],
                        });
                        if b - a >= MIN_SEGMENT {
                            self.surfaces.push(Surface {
                                link,
                                kind: SurfaceKind::Counter,
                                rect,
                                z: height,
                                approach: vec![wall.front()],
                                wall_ends: wall_low.into_iter().chain(wall_high).collect(),
                                sink_end,
                            });
                        }
                    }
                }
            }
        }
    }

    /// A free spot for a `sx` by `sy` footprint, at least a passage from
    /// everything.
    fn free_spot(&mut self, sx: f64, sy: f64) -> Option<Rect> {
        let [w, d] = self.size;
        let p = self.passage;
        for _ in 0..200 {
            if w - sx - 2.0 * p <= 0.0 || d - sy - 2.0 * p <= 0.0 {
                return None;
            }
            let x = self.uniform(p, w - sx - p);
            let y = self.uniform(p, d - sy - p);
            let r = Rect::new(x, y, mm(x + sx), mm(y + sy));
            if self.footprints.iter().all(|f| f.distance(&r) >= p) {
                return Some(r);
            }
        }
        None
    }

    fn island(&mut self) {
        let (long, short) = (self.uniform(1.2, 2.0), self.uniform(0.8, 1.0));
        let along_x = self.rng.chance(0.5);
        let (sx, sy) = if along_x {
            (long, short)
        } else {
            (short, long)
        };
        let Some(top) = self.free_spot(sx, sy) else {
            return;
        };
        let height = self.uniform(0.86, 0.92);
        let thickness = 0.04;
        // The top overhangs the cabinet on one long side (a breakfast bar).
        let overhang = if self.rng.chance(0.5) {
            self.uniform(0.15, 0.3)
        } else {
            0.0
        };
        let side = if self.rng.chance(0.5) { 1.0 } else { -1.0 };
        let mut body = top;
        match (along_x, side > 0.0) {
            (true, true) => body.y1 = mm(body.y1 - overhang),
            (true, false) => body.y0 = mm(body.y0 + overhang),
            (false, true) => body.x1 = mm(body.x1 - overhang),
            (false, false) => body.x0 = mm(body.x0 + overhang),
        }
        let n = self
            .surfaces
            .iter()
            .filter(|s| s.kind == SurfaceKind::Island)
            .count()
            + 1;
        let name = format!("island_{n}");
        self.parts.push(Part {
            link: format!("{name}_cabinet"),
            comment: format!(
                "kitchen island: its cabinet{}",
                if overhang > 0.0 {
                    format!(", the top overhanging it by {overhang:.2} m on one side")
                } else {
                    String::new()
                }
            ),
            boxes: vec![Cuboid::new(body, 0.0, mm(height - thickness))],
        });
        self.parts.push(Part {
            link: format!("{name}_top"),
            comment: format!("kitchen island: its top, at {height:.3} m"),
            boxes: vec![Cuboid::new(top, mm(height - thickness), height)],
        });
        self.surfaces.push(Surface {
            link: format!("{name}_top"),
            kind: SurfaceKind::Island,
            rect: top,
            z: height,
            approach: Edge::ALL.to_vec(),
            wall_ends: Vec::new(),
            sink_end: None,
        });
        self.footprints.push(top);
    }

    fn table(&mut self) {
        let (long, short) = (self.uniform(0.9, 1.6), self.uniform(0.7, 0.9));
        let (sx, sy) = if self.rng.chance(0.5) {
            (long, short)
        } else {
            (short, long)
        };
        let Some(top) = self.free_spot(sx, sy) else {
            return;
        };
        let height = self.uniform(0.72, 0.76);
        let thickness = 0.03;
        let overhang = self.uniform(0.05, 0.15);
        let name = "table_1";
        for (i, (x, y)) in [
            (top.x0 + overhang, top.y0 + overhang),
            (top.x1 - overhang - LEG, top.y0 + overhang),
            (top.x0 + overhang, top.y1 - overhang - LEG),
            (top.x1 - overhang - LEG, top.y1 - overhang - LEG),
        ]
        .into_iter()
        .enumerate()
        {
            let leg = Rect::new(mm(x), mm(y), mm(x + LEG), mm(y + LEG));
            self.parts.push(Part {
                link: format!("{name}_leg_{}", i + 1),
                comment: format!("table leg, {LEG} m square"),
                boxes: vec![Cuboid::new(leg, 0.0, mm(height - thickness))],
            });
        }
        self.parts.push(Part {
            link: format!("{name}_top"),
            comment: format!("table top at {height:.3} m, overhanging its legs by {overhang:.2} m"),
            boxes: vec![Cuboid::new(top, mm(height - thickness), height)],
        });
        self.surfaces.push(Surface {
            link: format!("{name}_top"),
            kind: SurfaceKind::Table,
            rect: top,
            z: height,
            approach: Edge::ALL.to_vec(),
            wall_ends: Vec::new(),
            sink_end: None,
        });
        self.footprints.push(top);
    }
}

/// How the furniture along a north or south wall uses a corner.
#[derive(Debug, Clone, Copy, PartialEq)]
enum CornerUse {
    /// Nothing near it.
    Free,
    /// Something of this depth reaches into the corner.
    Touching(f64),
    /// Something of this depth ends less than a passage plus a depth from it.
    Near(f64),
}

/// How `items` (along a wall of `length`) use its two corners.
fn corner_use(items: &[WallItem], length: f64) -> [CornerUse; 2] {
    let mut out = [CornerUse::Free; 2];
    if let Some(first) = items.first() {
        let (t0, _, depth) = first.span();
        out[0] = if t0 <= 1e-9 {
            CornerUse::Touching(depth)
        } else {
            CornerUse::Near(depth)
        };
    }
    if let Some(last) = items.last() {
        let (_, t1, depth) = last.span();
        out[1] = if t1 >= length - 1e-9 {
            CornerUse::Touching(depth)
        } else {
            CornerUse::Near(depth)
        };
    }
    out
}

impl Layout {
    /// The narrowest gap between two pieces of furniture, or between one
    /// and a wall, that is not zero (pieces that touch leave no passage
    /// between them); `None` when there is none.
    pub fn narrowest_gap(&self) -> Option<f64> {
        let room = Rect::new(0.0, 0.0, self.size[0], self.size[1]);
        let mut narrowest: Option<f64> = None;
        let mut consider = |g: f64| {
            if g > 1e-6 {
                narrowest = Some(narrowest.map_or(g, |n: f64| n.min(g)));
            }
        };
        for (i, a) in self.footprints.iter().enumerate() {
            for b in &self.footprints[i + 1..] {
                consider(a.distance(b));
            }
            for g in [
                a.x0 - room.x0,
                room.x1 - a.x1,
                a.y0 - room.y0,
                room.y1 - a.y1,
            ] {
                consider(g);
            }
        }
        narrowest
    }

    /// The distance from floor point `(x, y)` to the nearest furniture or
    /// wall.
    pub fn clearance(&self, x: f64, y: f64) -> f64 {
        let room = Rect::new(0.0, 0.0, self.size[0], self.size[1]);
        self.footprints
            .iter()
            .map(|f| f.distance_to(x, y))
            .fold(room.inner_clearance(x, y), f64::min)
    }
}

//! Floor rectangles and boxes: the few shapes a generated kitchen is made of.
//! Every length is in metres and rounded to the millimetre ([`mm`]) when it
//! is drawn, so that what the files say is what the generator checked.

/// `v` rounded to the millimetre.
pub fn mm(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// An axis-aligned rectangle on the floor (world x, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Lowest x.
    pub x0: f64,
    /// Lowest y.
    pub y0: f64,
    /// Highest x.
    pub x1: f64,
    /// Highest y.
    pub y1: f64,
}

impl Rect {
    /// The rectangle between two corners, in any order.
    pub fn new(xa: f64, ya: f64, xb: f64, yb: f64) -> Rect {
        Rect {
            x0: xa.min(xb),
            y0: ya.min(yb),
            x1: xa.max(xb),
            y1: ya.max(yb),
        }
    }

    /// Side lengths along x and y.
    pub fn size(&self) -> [f64; 2] {
        [self.x1 - self.x0, self.y1 - self.y0]
    }

    /// The shortest distance between the two rectangles (0 when they touch
    /// or overlap).
    ///
    /// ```
    /// use prospect_kitchens::geometry::Rect;
    /// let a = Rect::new(0.0, 0.0, 1.0, 1.0);
    /// assert_eq!(a.distance(&Rect::new(2.0, 0.5, 3.0, 3.0)), 1.0);
    /// assert!((a.distance(&Rect::new(4.0, 5.0, 6.0, 6.0)) - 5.0).abs() < 1e-12);
    /// assert_eq!(a.distance(&Rect::new(1.0, 0.0, 2.0, 1.0)), 0.0);
    /// ```
    pub fn distance(&self, other: &Rect) -> f64 {
        let gx = (other.x0 - self.x1).max(self.x0 - other.x1).max(0.0);
        let gy = (other.y0 - self.y1).max(self.y0 - other.y1).max(0.0);
        gx.hypot(gy)
    }

    /// The distance from point `(x, y)` to the rectangle (0 inside).
    pub fn distance_to(&self, x: f64, y: f64) -> f64 {
        let gx = (self.x0 - x).max(x - self.x1).max(0.0);
        let gy = (self.y0 - y).max(y - self.y1).max(0.0);
        gx.hypot(gy)
    }

    /// The distance from point `(x, y)` inside the rectangle to its nearest
    /// side (negative outside).
    pub fn inner_clearance(&self, x: f64, y: f64) -> f64 {
        (x - self.x0)
            .min(self.x1 - x)
            .min(y - self.y0)
            .min(self.y1 - y)
    }

    /// The rectangle grown by `m` on every side.
    pub fn grown(&self, m: f64) -> Rect {
        Rect {
            x0: self.x0 - m,
            y0: self.y0 - m,
            x1: self.x1 + m,
            y1: self.y1 + m,
        }
    }

    /// Whether `other` lies inside this rectangle (within `tolerance`).
    pub fn contains(&self, other: &Rect, tolerance: f64) -> bool {
        other.x0 >= self.x0 - tolerance
            && other.y0 >= self.y0 - tolerance
            && other.x1 <= self.x1 + tolerance
            && other.y1 <= self.y1 + tolerance
    }
}

/// An axis-aligned box: its footprint and its height range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid {
    /// The floor rectangle it covers.
    pub rect: Rect,
    /// Lowest z.
    pub z0: f64,
    /// Highest z.
    pub z1: f64,
}

impl Cuboid {
    /// A box over `rect` from `z0` to `z1`.
    pub fn new(rect: Rect, z0: f64, z1: f64) -> Cuboid {
        Cuboid { rect, z0, z1 }
    }

    /// Its centre (x, y, z).
    pub fn center(&self) -> [f64; 3] {
        [
            (self.rect.x0 + self.rect.x1) / 2.0,
            (self.rect.y0 + self.rect.y1) / 2.0,
            (self.z0 + self.z1) / 2.0,
        ]
    }

    /// Its full side lengths (x, y, z).
    pub fn size(&self) -> [f64; 3] {
        let [sx, sy] = self.rect.size();
        [sx, sy, self.z1 - self.z0]
    }
}

/// A side of an axis-aligned rectangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// The side at the lowest x.
    XMin,
    /// The side at the highest x.
    XMax,
    /// The side at the lowest y.
    YMin,
    /// The side at the highest y.
    YMax,
}

impl Edge {
    /// Every side.
    pub const ALL: [Edge; 4] = [Edge::XMin, Edge::XMax, Edge::YMin, Edge::YMax];

    /// Whether the side runs along x (it is at a fixed y).
    pub fn along_x(self) -> bool {
        matches!(self, Edge::YMin | Edge::YMax)
    }

    /// The point of `rect` at `depth` from this side, `lateral` from the
    /// low end of the side (the end at the lower x or y).
    pub fn point(self, rect: &Rect, depth: f64, lateral: f64) -> [f64; 2] {
        match self {
            Edge::YMin => [rect.x0 + lateral, rect.y0 + depth],
            Edge::YMax => [rect.x0 + lateral, rect.y1 - depth],
            Edge::XMin => [rect.x0 + depth, rect.y0 + lateral],
            Edge::XMax => [rect.x1 - depth, rect.y0 + lateral],
        }
    }

    /// The length of this side of `rect` and the rectangle's extent away
    /// from it.
    pub fn extents(self, rect: &Rect) -> (f64, f64) {
        let [sx, sy] = rect.size();
        if self.along_x() { (sx, sy) } else { (sy, sx) }
    }

    /// The distance of point `(x, y)` from this side of `rect`, inwards.
    pub fn depth_of(self, rect: &Rect, x: f64, y: f64) -> f64 {
        match self {
            Edge::YMin => y - rect.y0,
            Edge::YMax => rect.y1 - y,
            Edge::XMin => x - rect.x0,
            Edge::XMax => rect.x1 - x,
        }
    }
}

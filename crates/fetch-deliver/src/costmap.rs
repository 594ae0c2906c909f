//! Base-location costmaps: where the robot may stand to reach an object, to
//! place one, or to see a point. A costmap here is a sampler over a ring
//! around the reference point, rejecting spots whose footprint (the base's
//! inscribed circle) overlaps the floor plan of the environment, facing the
//! reference point. The full robot is checked only when it drives there, so
//! a spot the floor plan allows may still be a `navigation-goal-in-collision`
//! (the base's corners and the arms stick out of the inscribed circle), as
//! with CRAM's occupancy-grid costmaps.

use prospect_world::{BasePose, StaticWorld};

use crate::random::Rng;

/// The floor plan of an environment: axis-aligned rectangles of everything
/// the base could hit, and the region the base can drive to from where it
/// starts (a grid flood-filled from the start through free cells), so that
/// no costmap offers a spot behind a wall.
#[derive(Debug, Clone, Default)]
pub struct FloorPlan {
    rects: Vec<[f64; 4]>,
    reachable: Option<ReachGrid>,
}

/// Cells of the floor the base centre can reach.
#[derive(Debug, Clone)]
struct ReachGrid {
    origin: [f64; 2],
    cell: f64,
    size: [usize; 2],
    reachable: Vec<bool>,
}

/// Side of a reachability cell (metres).
pub const REACH_CELL: f64 = 0.05;

impl ReachGrid {
    fn index(&self, x: f64, y: f64) -> Option<usize> {
        let i = ((x - self.origin[0]) / self.cell).floor();
        let j = ((y - self.origin[1]) / self.cell).floor();
        if i < 0.0 || j < 0.0 || i >= self.size[0] as f64 || j >= self.size[1] as f64 {
            return None;
        }
        Some(j as usize * self.size[0] + i as usize)
    }
}

/// Obstacles lower than this (metres) are not in the floor plan (the base drives over them).
const FLOOR_CLEARANCE: f64 = 0.02;
/// Obstacles higher than this are not in the floor plan (the robot passes under them).
const ROBOT_HEIGHT: f64 = 1.6;

impl FloorPlan {
    /// The floor plan of the environment of `statics`.
    pub fn new(statics: &StaticWorld) -> FloorPlan {
        let rects = statics
            .environment()
            .shapes()
            .iter()
            .filter(|s| {
                f64::from(s.aabb.maxs.z) > FLOOR_CLEARANCE
                    && f64::from(s.aabb.mins.z) < ROBOT_HEIGHT
            })
            .map(|s| {
                [
                    f64::from(s.aabb.mins.x),
                    f64::from(s.aabb.mins.y),
                    f64::from(s.aabb.maxs.x),
                    f64::from(s.aabb.maxs.y),
                ]
            })
            .collect();
        FloorPlan {
            rects,
            reachable: None,
        }
    }

    /// This floor plan with the region a base of `radius` can drive to from
    /// `(x, y)` computed (4-connected flood fill over free cells of
    /// [`REACH_CELL`] within the environment's bounds plus a margin).
    pub fn with_reachable_from(mut self, x: f64, y: f64, radius: f64) -> FloorPlan {
        let (mut lo, mut hi) = ([x, y], [x, y]);
        for [x0, y0, x1, y1] in &self.rects {
            lo = [lo[0].min(*x0), lo[1].min(*y0)];
            hi = [hi[0].max(*x1), hi[1].max(*y1)];
        }
        let margin = 1.0;
        let origin = [lo[0] - margin, lo[1] - margin];
        let size = [
            ((hi[0] - lo[0] + 2.0 * margin) / REACH_CELL).ceil() as usize + 1,
            ((hi[1] - lo[1] + 2.0 * margin) / REACH_CELL).ceil() as usize + 1,
        ];
        if size[0].saturating_mul(size[1]) > 4_000_000 {
            return self; // an environment too large for the grid: no reachability test
        }
        let mut grid = ReachGrid {
            origin,
            cell: REACH_CELL,
            size,
            reachable: vec![false; size[0] * size[1]],
        };
        let centre = |k: usize| {
            let (i, j) = (k % size[0], k / size[0]);
            (
                origin[0] + (i as f64 + 0.5) * REACH_CELL,
                origin[1] + (j as f64 + 0.5) * REACH_CELL,
            )
        };
        let Some(start) = grid.index(x, y) else {
            return self;
        };
        let mut stack = vec![start];
        let mut seen = vec![false; grid.reachable.len()];
        seen[start] = true;
        while let Some(k) = stack.pop() {
            let (cx, cy) = centre(k);
            if !self.is_free(cx, cy, radius) && k != start {
                continue;
            }
            grid.reachable[k] = true;
            let (i, j) = (k % size[0], k / size[0]);
            let mut push = |n: usize| {
                if !seen[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            };
            if i > 0 {
                push(k - 1);
            }
            if i + 1 < size[0] {
                push(k + 1);
            }
            if j > 0 {
                push(k - size[0]);
            }
            if j + 1 < size[1] {
                push(k + size[0]);
            }
        }
        self.reachable = Some(grid);
        self
    }

    /// Whether the base can drive to `(x, y)` from where it started (always
    /// `true` when no reachable region was computed).
    pub fn is_reachable(&self, x: f64, y: f64) -> bool {
        match &self.reachable {
            None => true,
            Some(g) => g.index(x, y).is_some_and(|k| g.reachable[k]),
        }
    }

    /// Whether a circle of `radius` at `(x, y)` is free of every obstacle.
    pub fn is_free(&self, x: f64, y: f64, radius: f64) -> bool {
        self.rects.iter().all(|[x0, y0, x1, y1]| {
            let dx = (x0 - x).max(0.0).max(x - x1);
            let dy = (y0 - y).max(0.0).max(y - y1);
            dx * dx + dy * dy > radius * radius
        })
    }
}

/// A ring-shaped costmap around a reference point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ring {
    /// The reference point (world x, y).
    pub center: [f64; 2],
    /// Nearest distance of the base from the reference point.
    pub min_radius: f64,
    /// Farthest distance.
    pub max_radius: f64,
    /// Standard deviation of the heading around "facing the reference".
    pub yaw_sigma: f64,
}

impl Ring {
    /// A base pose from the ring whose footprint of `footprint` radius is
    /// free in `plan`, facing the reference point; `None` after `tries`
    /// rejected samples.
    pub fn sample(
        &self,
        plan: &FloorPlan,
        footprint: f64,
        rng: &mut Rng,
        tries: usize,
    ) -> Option<BasePose> {
        self.sample_where(plan, footprint, rng, tries, |_| true)
    }

    /// As [`sample`](Self::sample), keeping only base poses that `accept`
    /// (e.g. a check of the robot's own shapes at the pose); a rejected pose
    /// counts as one of the `tries`.
    pub fn sample_where(
        &self,
        plan: &FloorPlan,
        footprint: f64,
        rng: &mut Rng,
        tries: usize,
        mut accept: impl FnMut(BasePose) -> bool,
    ) -> Option<BasePose> {
        for _ in 0..tries {
            // Uniform over the ring's area.
            let r2 = rng.uniform(
                self.min_radius * self.min_radius,
                self.max_radius * self.max_radius,
            );
            let r = r2.sqrt();
            let a = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
            let (x, y) = (self.center[0] + r * a.cos(), self.center[1] + r * a.sin());
            if plan.is_free(x, y, footprint) && plan.is_reachable(x, y) {
                let yaw =
                    (self.center[1] - y).atan2(self.center[0] - x) + rng.normal(self.yaw_sigma);
                let pose = BasePose { x, y, yaw };
                if accept(pose) {
                    return Some(pose);
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_plan_rejects_overlaps() {
        let plan = FloorPlan {
            rects: vec![[0.0, 0.0, 1.0, 1.0]],
            reachable: None,
        };
        assert!(!plan.is_free(0.5, 0.5, 0.1));
        assert!(!plan.is_free(1.2, 0.5, 0.3));
        assert!(plan.is_free(1.5, 0.5, 0.3));
        assert!(!plan.is_free(1.2, 1.2, 0.3));
        assert!(plan.is_free(1.3, 1.3, 0.3));
    }

    #[test]
    fn nothing_behind_a_wall_is_reachable() {
        // A room 0..4 x 0..4 with walls 0.1 thick, and a spot outside it.
        let walls = vec![
            [0.0, 0.0, 4.0, 0.1],
            [0.0, 3.9, 4.0, 4.0],
            [0.0, 0.0, 0.1, 4.0],
            [3.9, 0.0, 4.0, 4.0],
        ];
        let plan = FloorPlan {
            rects: walls,
            reachable: None,
        }
        .with_reachable_from(2.0, 2.0, 0.3);
        assert!(plan.is_reachable(2.0, 2.0));
        assert!(plan.is_reachable(3.5, 0.5));
        assert!(!plan.is_reachable(4.5, 2.0), "behind the east wall");
        assert!(
            !plan.is_reachable(0.15, 2.0),
            "too close to the wall for the base"
        );
    }

    #[test]
    fn ring_samples_face_the_centre() {
        let plan = FloorPlan::default();
        let ring = Ring {
            center: [1.0, 2.0],
            min_radius: 0.5,
            max_radius: 0.8,
            yaw_sigma: 0.0,
        };
        let mut rng = Rng::new(4);
        for _ in 0..100 {
            let b = ring.sample(&plan, 0.3, &mut rng, 10).unwrap();
            let d = ((b.x - 1.0).powi(2) + (b.y - 2.0).powi(2)).sqrt();
            assert!((0.5..=0.8).contains(&d));
            let towards = (2.0 - b.y).atan2(1.0 - b.x);
            assert!((towards - b.yaw).abs() < 1e-9);
        }
    }
}

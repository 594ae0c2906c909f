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
/// the base could hit.
#[derive(Debug, Clone, Default)]
pub struct FloorPlan {
    rects: Vec<[f64; 4]>,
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
        FloorPlan { rects }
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
        for _ in 0..tries {
            // Uniform over the ring's area.
            let r2 = rng.uniform(
                self.min_radius * self.min_radius,
                self.max_radius * self.max_radius,
            );
            let r = r2.sqrt();
            let a = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
            let (x, y) = (self.center[0] + r * a.cos(), self.center[1] + r * a.sin());
            if plan.is_free(x, y, footprint) {
                let yaw =
                    (self.center[1] - y).atan2(self.center[0] - x) + rng.normal(self.yaw_sigma);
                return Some(BasePose { x, y, yaw });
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
        };
        assert!(!plan.is_free(0.5, 0.5, 0.1));
        assert!(!plan.is_free(1.2, 0.5, 0.3));
        assert!(plan.is_free(1.5, 0.5, 0.3));
        assert!(!plan.is_free(1.2, 1.2, 0.3));
        assert!(plan.is_free(1.3, 1.3, 0.3));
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

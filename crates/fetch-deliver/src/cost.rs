//! Cost functions that rank the successful rollouts of a projection: the
//! paper's distance heuristic, the fewest failures, or any closure.

use std::sync::Arc;

use prospect_world::BasePose;

use crate::projected::Rollout;
use crate::teleport::wrap_angle;

/// Metres of driving one radian of turning costs, in the distance heuristic.
pub const TURN_WEIGHT_M_PER_RAD: f64 = 0.3;

/// A user cost function: lower is better.
pub type CostFn = Arc<dyn Fn(&Rollout, BasePose) -> f64 + Send + Sync>;

/// How a projection ranks its successful rollouts.
#[derive(Clone)]
pub enum CostFunction {
    /// The paper's `pick-best-parameters-by-distance`: the length of the
    /// route from the current base pose to the pick base pose to the place
    /// base pose, turning included.
    Distance,
    /// The rollout with the fewest failures (ties broken by distance).
    Failures,
    /// A user closure of the rollout and the current base pose.
    Custom(String, CostFn),
}

impl std::fmt::Debug for CostFunction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl CostFunction {
    /// Its name, for reports.
    pub fn name(&self) -> &str {
        match self {
            CostFunction::Distance => "distance",
            CostFunction::Failures => "failures",
            CostFunction::Custom(name, _) => name,
        }
    }

    /// The cost of a successful rollout when the robot stands at `from`.
    pub fn cost(&self, rollout: &Rollout, from: BasePose) -> f64 {
        match self {
            CostFunction::Distance => rollout.parameters.as_ref().map_or(f64::INFINITY, |p| {
                route_length(from, &[p.pick_base_pose(), p.place_base_pose()])
            }),
            CostFunction::Failures => {
                let d = CostFunction::Distance.cost(rollout, from);
                rollout.failures.total as f64 + d.min(1e6) * 1e-6
            }
            CostFunction::Custom(_, f) => f(rollout, from),
        }
    }
}

/// Route length through `stops` from `from`: straight segments, plus the
/// turning at each stop (to face along the segment, then to the stop's
/// heading), weighted by [`TURN_WEIGHT_M_PER_RAD`].
///
/// ```
/// use prospect_fetch_deliver::cost::route_length;
/// use prospect_world::BasePose;
/// let a = BasePose { x: 0.0, y: 0.0, yaw: 0.0 };
/// let b = BasePose { x: 2.0, y: 0.0, yaw: 0.0 };
/// assert!((route_length(a, &[b]) - 2.0).abs() < 1e-12);
/// ```
pub fn route_length(from: BasePose, stops: &[BasePose]) -> f64 {
    let mut at = from;
    let mut total = 0.0;
    for s in stops {
        let (dx, dy) = (s.x - at.x, s.y - at.y);
        let d = (dx * dx + dy * dy).sqrt();
        let turn = if d > 1e-6 {
            let heading = dy.atan2(dx);
            wrap_angle(heading - at.yaw).abs() + wrap_angle(s.yaw - heading).abs()
        } else {
            wrap_angle(s.yaw - at.yaw).abs()
        };
        total += d + TURN_WEIGHT_M_PER_RAD * turn;
        at = *s;
    }
    total
}

//! Time in a run: the simulated clock for decisions and the wall clock
//! recorded beside it.

use serde::{Deserialize, Serialize};
use std::time::Duration;

/// A point on the simulated clock of a run, in nanoseconds since its start.
///
/// Plans decide with simulated time only; it advances when process modules
/// [`sleep`](crate::Ctx::sleep), so results never depend on the machine's
/// speed.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(transparent)]
pub struct SimTime(pub u64);

impl SimTime {
    /// The start of every run.
    pub const ZERO: SimTime = SimTime(0);

    /// Seconds since the start of the run (a division, correctly rounded:
    /// whole seconds come out whole).
    ///
    /// ```
    /// use prospect_plan_core::SimTime;
    /// // Regression: `ns * 1e-9` made this 15.000000000000002.
    /// assert_eq!(SimTime(15_000_000_000).as_secs_f64(), 15.0);
    /// assert_eq!(SimTime(1_500_000_000).as_secs_f64(), 1.5);
    /// ```
    pub fn as_secs_f64(self) -> f64 {
        self.0 as f64 / 1e9
    }

    /// `self` advanced by `d` (saturating).
    pub fn after(self, d: Duration) -> SimTime {
        SimTime(
            self.0
                .saturating_add(u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)),
        )
    }
}

impl std::fmt::Display for SimTime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.3} s", self.as_secs_f64())
    }
}

/// When something happened: on the simulated clock, and on the wall clock
/// (nanoseconds since the run started, for performance figures only).
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
pub struct Timestamp {
    /// Simulated time: what plans and introspection reason with.
    pub sim: SimTime,
    /// Wall-clock nanoseconds since the start of the run.
    pub wall_ns: u64,
}

impl Timestamp {
    /// Wall-clock seconds since the start of the run.
    pub fn wall_secs_f64(self) -> f64 {
        self.wall_ns as f64 / 1e9
    }
}

//! The order in which a projection starts its rollouts: the longest
//! expected first, expected from how long earlier rollouts took.
//!
//! A batch has few rollouts (the paper: 4 on however many cores) and they
//! differ in length by an order of magnitude: one whose first arm and grasp
//! works ends after a few key poses, one whose first choice fails relocates
//! many times.
//! Taken in index order, the longest one often starts last and runs alone
//! while the other cores wait. Started first, it overlaps with the short
//! ones (longest processing time first, Graham's rule).
//!
//! How long a rollout takes depends most on its first choice of arm and
//! grasp, so [`RolloutDurations`] remembers, per object type and first
//! choice, a moving average of the rollouts' wall times. It only decides
//! which rollout a free core takes next: every rollout still has its own
//! seed and results are returned by index, so the projection's outcome is
//! the same whatever the memory holds.

use std::collections::HashMap;
use std::sync::Mutex;

/// The weight of the newest wall time in the moving average.
const NEWEST_WEIGHT: f64 = 0.2;

/// What a rollout's length is expected from: the object's type and the
/// rollout's first arm and grasp (`None` when the object allows none).
type Key = (String, Option<(String, String)>);

/// Expected wall time of a rollout, per object type and first choice of
/// arm and grasp: an exponential moving average of the rollouts seen.
/// Shared by the projections of one domain (thread-safe).
///
/// ```
/// use prospect_fetch_deliver::rollout_order::RolloutDurations;
/// let d = RolloutDurations::default();
/// let left = Some(("left".to_string(), "top".to_string()));
/// let right = Some(("right".to_string(), "top".to_string()));
/// d.record("cup", &left, 0.4);
/// d.record("cup", &right, 3.0);
/// // The right-arm rollout (expected 3 ms) starts first.
/// assert_eq!(d.longest_first("cup", &[left, right]), vec![1, 0]);
/// ```
#[derive(Debug, Default)]
pub struct RolloutDurations {
    expected_ms: Mutex<HashMap<Key, f64>>,
}

impl RolloutDurations {
    /// The expected wall time (milliseconds) of a rollout for an object of
    /// type `object_type` whose first choice is `first`, if one has been
    /// recorded.
    pub fn expected_ms(&self, object_type: &str, first: &Option<(String, String)>) -> Option<f64> {
        let map = self.expected_ms.lock().ok()?;
        map.get(&(object_type.to_owned(), first.clone())).copied()
    }

    /// Records that such a rollout took `wall_ms` milliseconds (a
    /// non-finite or negative time is ignored).
    pub fn record(&self, object_type: &str, first: &Option<(String, String)>, wall_ms: f64) {
        if !(wall_ms.is_finite() && wall_ms >= 0.0) {
            return;
        }
        let Ok(mut map) = self.expected_ms.lock() else {
            return;
        };
        map.entry((object_type.to_owned(), first.clone()))
            .and_modify(|m| *m += NEWEST_WEIGHT * (wall_ms - *m))
            .or_insert(wall_ms);
    }

    /// A copy of what is remembered now, for [`restore`](Self::restore): a
    /// benchmark that times the same projection several ways gives each
    /// the same history.
    pub fn snapshot(&self) -> RolloutDurations {
        let map = self
            .expected_ms
            .lock()
            .map(|m| m.clone())
            .unwrap_or_default();
        RolloutDurations {
            expected_ms: Mutex::new(map),
        }
    }

    /// Replaces what is remembered with the contents of `from`.
    pub fn restore(&self, from: &RolloutDurations) {
        let map = from
            .expected_ms
            .lock()
            .map(|m| m.clone())
            .unwrap_or_default();
        if let Ok(mut mine) = self.expected_ms.lock() {
            *mine = map;
        }
    }

    /// The indices of `firsts` (each rollout's first choice) in the order
    /// to start them: longest expected first. A first choice never seen
    /// counts as the mean of those seen for the type (or as equal to all
    /// others when none was); ties keep index order.
    pub fn longest_first(
        &self,
        object_type: &str,
        firsts: &[Option<(String, String)>],
    ) -> Vec<usize> {
        let expected: Vec<Option<f64>> = firsts
            .iter()
            .map(|f| self.expected_ms(object_type, f))
            .collect();
        let known: Vec<f64> = expected.iter().flatten().copied().collect();
        let fallback = if known.is_empty() {
            0.0
        } else {
            known.iter().sum::<f64>() / known.len() as f64
        };
        let mut order: Vec<usize> = (0..firsts.len()).collect();
        order.sort_by(|&a, &b| {
            let (ea, eb) = (
                expected[a].unwrap_or(fallback),
                expected[b].unwrap_or(fallback),
            );
            eb.total_cmp(&ea)
        });
        order
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn choice(arm: &str, grasp: &str) -> Option<(String, String)> {
        Some((arm.to_owned(), grasp.to_owned()))
    }

    #[test]
    fn nothing_recorded_keeps_index_order() {
        let d = RolloutDurations::default();
        let firsts = [choice("left", "top"), choice("right", "front"), None];
        assert_eq!(d.longest_first("milk", &firsts), vec![0, 1, 2]);
    }

    #[test]
    fn longest_expected_starts_first_and_unknown_counts_as_the_mean() {
        let d = RolloutDurations::default();
        d.record("milk", &choice("left", "top"), 1.0);
        d.record("milk", &choice("right", "front"), 5.0);
        let firsts = [
            choice("left", "top"),
            choice("left", "back"), // unseen: the mean, 3 ms
            choice("right", "front"),
        ];
        assert_eq!(d.longest_first("milk", &firsts), vec![2, 1, 0]);
        // Types are kept apart.
        assert_eq!(d.longest_first("cup", &firsts), vec![0, 1, 2]);
    }

    #[test]
    fn a_restored_snapshot_forgets_what_came_after_it() {
        let d = RolloutDurations::default();
        let (a, b) = (choice("left", "top"), choice("right", "top"));
        d.record("cup", &a, 1.0);
        let snap = d.snapshot();
        d.record("cup", &b, 9.0);
        d.record("cup", &a, 100.0);
        d.restore(&snap);
        assert_eq!(d.expected_ms("cup", &a), Some(1.0));
        assert_eq!(d.expected_ms("cup", &b), None);
    }

    #[test]
    fn the_average_moves_towards_new_times_and_ignores_bad_ones() {
        let d = RolloutDurations::default();
        let c = choice("left", "top");
        d.record("bowl", &c, 10.0);
        d.record("bowl", &c, 0.0);
        d.record("bowl", &c, f64::NAN);
        d.record("bowl", &c, -1.0);
        let e = d.expected_ms("bowl", &c).unwrap_or(f64::NAN);
        assert!((e - 10.0 * (1.0 - NEWEST_WEIGHT)).abs() < 1e-12, "{e}");
    }
}

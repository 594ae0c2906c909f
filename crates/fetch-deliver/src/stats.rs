//! Statistics for the experiment tables: means with 95% confidence intervals
//! for per-run counts, and Wilson score intervals for success rates.

use serde::Serialize;

/// z for a two-sided 95% interval.
const Z95: f64 = 1.959_963_984_540_054;

/// A mean (or a rate) with its 95% confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// The point estimate.
    pub value: f64,
    /// Lower end of the 95% confidence interval.
    pub ci_low: f64,
    /// Upper end of the 95% confidence interval.
    pub ci_high: f64,
    /// How many samples it is computed from.
    pub n: usize,
}

impl Estimate {
    /// The mean of `samples` with a normal-approximation 95% interval
    /// (`mean ± 1.96·s/√n`). An empty sample gives zeros with `n = 0`.
    ///
    /// ```
    /// use prospect_fetch_deliver::stats::Estimate;
    /// let e = Estimate::mean(&[1.0, 2.0, 3.0]);
    /// assert!((e.value - 2.0).abs() < 1e-12);
    /// assert!(e.ci_low < 2.0 && e.ci_high > 2.0);
    /// ```
    pub fn mean(samples: &[f64]) -> Self {
        let n = samples.len();
        if n == 0 {
            return Self {
                value: 0.0,
                ci_low: 0.0,
                ci_high: 0.0,
                n,
            };
        }
        let mean = samples.iter().sum::<f64>() / n as f64;
        let half = if n > 1 {
            let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            Z95 * (var / n as f64).sqrt()
        } else {
            0.0
        };
        Self {
            value: mean,
            ci_low: mean - half,
            ci_high: mean + half,
            n,
        }
    }

    /// A proportion `successes / trials` with the Wilson score 95% interval,
    /// which stays inside [0, 1] and is sensible near 0% and 100%.
    ///
    /// ```
    /// use prospect_fetch_deliver::stats::Estimate;
    /// let e = Estimate::proportion(1000, 1000);
    /// assert_eq!(e.value, 1.0);
    /// assert!(e.ci_low > 0.99 && e.ci_high <= 1.0);
    /// ```
    pub fn proportion(successes: usize, trials: usize) -> Self {
        if trials == 0 {
            return Self {
                value: 0.0,
                ci_low: 0.0,
                ci_high: 0.0,
                n: 0,
            };
        }
        let n = trials as f64;
        let p = successes as f64 / n;
        let z2 = Z95 * Z95;
        let denom = 1.0 + z2 / n;
        let centre = (p + z2 / (2.0 * n)) / denom;
        let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
        Self {
            value: p,
            ci_low: (centre - half).max(0.0),
            ci_high: (centre + half).min(1.0),
            n: trials,
        }
    }
}

/// The median and the given percentile of a sample (nearest rank), sorting a
/// copy. Returns `None` for an empty sample or a NaN in it.
///
/// ```
/// use prospect_fetch_deliver::stats::percentile;
/// assert_eq!(percentile(&[3.0, 1.0, 2.0], 50.0), Some(2.0));
/// assert_eq!(percentile(&[], 50.0), None);
/// ```
pub fn percentile(samples: &[f64], pct: f64) -> Option<f64> {
    if samples.is_empty() || samples.iter().any(|x| x.is_nan()) {
        return None;
    }
    let mut v = samples.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = ((pct / 100.0) * v.len() as f64).ceil() as usize;
    v.get(rank.clamp(1, v.len()) - 1).copied()
}

//! Estimates over runs, for experiment tables: means with seeded bootstrap
//! percentile intervals for per-run counts and durations, and Wilson score
//! intervals for success rates.
//!
//! Why not the normal approximation (`mean ± 1.96·s/√n`) for means: the
//! experiment's means are of non-negative, skewed samples (most runs have no
//! failure, a few have many), and the symmetric normal interval runs below
//! zero for them ("0.15 [-0.06, 0.36]" failures per run). A percentile
//! bootstrap interval is made of resampled means, so it stays inside the
//! sample's range and is as lopsided as the sample is.

use serde::Serialize;

use prospect_plan_core::derive_seed;

/// z for a two-sided 95% interval.
const Z95: f64 = 1.959_963_984_540_054;

/// The share of resampled means below a percentile bootstrap interval (and
/// above it): a two-sided 95% interval.
const TAIL: f64 = 0.025;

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

/// The tunables of the bootstrap behind [`Estimate::mean_with`].
///
/// The defaults are what [`Estimate::mean`] uses, so that the CLI, the HTML
/// report and `prospect.sweep` in Python give the same intervals for the
/// same samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bootstrap {
    /// How many resamples are drawn (B). With `(B + 1)·0.025` a whole
    /// number, the interval's ends are order statistics with no
    /// interpolation; 1999 puts them at the 50th smallest and the 50th
    /// largest resampled mean. 0 is taken as 1.
    pub resamples: usize,
    /// The seed of the resampling: resample `b` draws its indices from a
    /// SplitMix64 stream seeded with `derive_seed(seed, b)`.
    pub seed: u64,
}

impl Default for Bootstrap {
    fn default() -> Self {
        Self {
            resamples: 1999,
            seed: 0x5EED_B007_57A7_0001,
        }
    }
}

/// SplitMix64 (Steele, Lea and Flood 2014): a tiny generator whose output
/// depends only on its seed, so a resample is the same on every machine,
/// thread count and version of the `rand` crates.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// An index in `0..n` (multiply-shift; its bias, below `n / 2^64`, is
    /// far under the bootstrap's own Monte Carlo error).
    fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }
}

impl Estimate {
    fn degenerate(value: f64, n: usize) -> Self {
        Self {
            value,
            ci_low: value,
            ci_high: value,
            n,
        }
    }

    /// The mean of `samples` with a 95% percentile bootstrap interval, for
    /// per-run counts (failures per run) and durations (simulated runtime,
    /// projection wall time) — [`Estimate::mean_with`] with
    /// [`Bootstrap::default`] (1999 resamples, a fixed seed).
    ///
    /// The interval holds the middle 95% of the means of resamples drawn
    /// with replacement from `samples`: it lies within the sample's
    /// `[min, max]` (never below zero for counts), contains the mean, and is
    /// lopsided when the sample is, where the normal approximation
    /// `mean ± 1.96·s/√n` is symmetric and runs out of the data's range. It
    /// is deterministic: the same samples in the same order give the same
    /// interval, on any number of threads.
    ///
    /// An empty sample gives zeros with `n = 0`; one sample, or samples all
    /// equal, give the degenerate interval `[mean, mean]`; a non-finite
    /// mean (a NaN or an infinity among the samples) gives the degenerate
    /// interval at that mean.
    ///
    /// ```
    /// use prospect_introspect::Estimate;
    /// // 97 runs without a failure and 3 with 50: a mean of 1.5 failures per run.
    /// let mut runs = vec![0.0; 97];
    /// runs.extend([50.0; 3]);
    /// let e = Estimate::mean(&runs);
    /// assert!((e.value - 1.5).abs() < 1e-12);
    /// // mean ± 1.96·s/√n would start below zero (at -0.18); the bootstrap does not.
    /// assert!(e.ci_low >= 0.0 && e.ci_low <= e.value && e.value <= e.ci_high);
    /// assert!(e.ci_high - e.value > e.value - e.ci_low);
    /// assert_eq!(e, Estimate::mean(&runs));
    /// ```
    pub fn mean(samples: &[f64]) -> Self {
        Self::mean_with(samples, &Bootstrap::default())
    }

    /// [`Estimate::mean`] with the given bootstrap tunables.
    ///
    /// Resample `b` (of `bootstrap.resamples`) draws `n` indices from its
    /// own SplitMix64 stream (seeded with `derive_seed(bootstrap.seed, b)`)
    /// and sums the samples in draw order; the interval's ends are the
    /// `k`-th smallest and `k`-th largest resampled means, with
    /// `k = max(1, ⌊(B + 1)·0.025⌋)`, widened to contain the mean if Monte
    /// Carlo error put it outside. The cost is `B·n` draws.
    ///
    /// ```
    /// use prospect_introspect::{Bootstrap, Estimate};
    /// let runs = [0.0, 0.0, 1.0, 0.0, 4.0, 0.0, 2.0, 0.0];
    /// let a = Estimate::mean_with(&runs, &Bootstrap { resamples: 999, seed: 1 });
    /// let b = Estimate::mean_with(&runs, &Bootstrap { resamples: 999, seed: 2 });
    /// // Another seed moves the ends a little, within the sample's range.
    /// assert_eq!(a.value, b.value);
    /// assert!((a.ci_high - b.ci_high).abs() < 0.25);
    /// assert!(a.ci_low >= 0.0 && b.ci_high <= 4.0);
    /// ```
    pub fn mean_with(samples: &[f64], bootstrap: &Bootstrap) -> Self {
        let n = samples.len();
        if n == 0 {
            return Self::degenerate(0.0, 0);
        }
        let mean = samples.iter().sum::<f64>() / n as f64;
        let (min, max) = samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
        if !mean.is_finite() || min == max {
            return Self::degenerate(mean, n);
        }
        let resamples = bootstrap.resamples.max(1);
        let mut means: Vec<f64> = (0..resamples as u64)
            .map(|b| {
                let mut rng = SplitMix64(derive_seed(bootstrap.seed, b));
                let mut sum = 0.0;
                for _ in 0..n {
                    sum += samples[rng.below(n)];
                }
                sum / n as f64
            })
            .collect();
        means.sort_by(f64::total_cmp);
        let k = ((((resamples + 1) as f64) * TAIL).floor() as usize).clamp(1, resamples);
        Self {
            value: mean,
            ci_low: means[k - 1].min(mean),
            ci_high: means[resamples - k].max(mean),
            n,
        }
    }

    /// A proportion `successes / trials` with the Wilson score 95% interval,
    /// which stays inside [0, 1], contains the rate and is sensible near 0%
    /// and 100% (where the normal approximation collapses to a point). Rates
    /// keep Wilson rather than the bootstrap: it is exact arithmetic, costs
    /// nothing, and the bootstrap of a rate of 100% would be the point
    /// `[1, 1]`.
    ///
    /// ```
    /// use prospect_introspect::Estimate;
    /// let e = Estimate::proportion(1000, 1000);
    /// assert_eq!(e.value, 1.0);
    /// assert!(e.ci_low > 0.99 && e.ci_high == 1.0);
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
        // The Wilson interval contains p; min/max keep it so at p = 0 and
        // p = 1, where rounding would otherwise put an end a hair inside.
        Self {
            value: p,
            ci_low: (centre - half).max(0.0).min(p),
            ci_high: (centre + half).min(1.0).max(p),
            n: trials,
        }
    }
}

/// The median and the given percentile of a sample (nearest rank), sorting a
/// copy. Returns `None` for an empty sample or a NaN in it.
///
/// ```
/// use prospect_introspect::percentile;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The normal approximation the bootstrap replaced, for comparison.
    fn normal(samples: &[f64]) -> (f64, f64) {
        let n = samples.len() as f64;
        let mean = samples.iter().sum::<f64>() / n;
        let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let half = Z95 * (var / n).sqrt();
        (mean - half, mean + half)
    }

    #[test]
    fn a_skewed_sample_gets_an_interval_inside_its_range_and_lopsided() {
        // Failures per run as the experiment sees them: mostly none, a few
        // runs with many.
        let mut runs = vec![0.0; 96];
        runs.extend([2.0, 5.0, 40.0, 60.0]);
        let (min, max) = (0.0, 60.0);
        let e = Estimate::mean(&runs);
        assert_eq!(e.n, 100);
        assert!((e.value - 1.07).abs() < 1e-12, "{e:?}");
        assert!(min <= e.ci_low && e.ci_high <= max, "{e:?}");
        assert!(e.ci_low < e.value && e.value < e.ci_high, "{e:?}");
        // Not symmetric: the upper arm is the longer, as the sample's tail is.
        let (below, above) = (e.value - e.ci_low, e.ci_high - e.value);
        assert!(above > 1.1 * below, "{e:?}: {below} below, {above} above");
        // The normal approximation on the same sample runs below zero.
        let (low, _) = normal(&runs);
        assert!(low < 0.0, "{low}");
    }

    #[test]
    fn a_symmetric_sample_gets_about_the_normal_interval() {
        let runs: Vec<f64> = (0..1000).map(|i| f64::from(i % 21)).collect();
        let e = Estimate::mean(&runs);
        let (low, high) = normal(&runs);
        let half = (high - low) / 2.0;
        assert!(
            (e.ci_low - low).abs() < 0.08 * half,
            "{e:?} vs [{low}, {high}]"
        );
        assert!(
            (e.ci_high - high).abs() < 0.08 * half,
            "{e:?} vs [{low}, {high}]"
        );
    }

    #[test]
    fn the_same_samples_give_the_same_interval_and_another_seed_a_close_one() {
        let runs: Vec<f64> = (0..300).map(|i| f64::from((i * 7919) % 13 / 9)).collect();
        let e = Estimate::mean(&runs);
        assert_eq!(e, Estimate::mean(&runs));
        let other = Estimate::mean_with(
            &runs,
            &Bootstrap {
                seed: 42,
                ..Bootstrap::default()
            },
        );
        assert_eq!(other.value, e.value);
        let width = e.ci_high - e.ci_low;
        assert!(
            (other.ci_low - e.ci_low).abs() < 0.1 * width,
            "{e:?} vs {other:?}"
        );
        assert!(
            (other.ci_high - e.ci_high).abs() < 0.1 * width,
            "{e:?} vs {other:?}"
        );
    }

    #[test]
    fn empty_single_and_constant_samples_give_degenerate_intervals() {
        let zero = Estimate {
            value: 0.0,
            ci_low: 0.0,
            ci_high: 0.0,
            n: 0,
        };
        assert_eq!(Estimate::mean(&[]), zero);
        let one = Estimate::mean(&[3.5]);
        assert_eq!(
            (one.value, one.ci_low, one.ci_high, one.n),
            (3.5, 3.5, 3.5, 1)
        );
        let same = Estimate::mean(&[0.25; 40]);
        assert!((same.value - 0.25).abs() < 1e-12 && same.ci_low == same.ci_high);
        let nan = Estimate::mean(&[1.0, f64::NAN]);
        assert!(nan.value.is_nan() && nan.ci_low.is_nan() && nan.ci_high.is_nan());
        let two = Estimate::mean_with(
            &[0.0, 1.0],
            &Bootstrap {
                resamples: 0,
                seed: 3,
            },
        );
        assert!(two.ci_low <= 0.5 && 0.5 <= two.ci_high);
    }

    #[test]
    fn wilson_stays_in_zero_one() {
        for (s, t) in [(0, 10), (1, 10), (10, 10), (0, 1), (1, 1), (500, 1000)] {
            let e = Estimate::proportion(s, t);
            assert!(
                0.0 <= e.ci_low && e.ci_low <= e.value && e.value <= e.ci_high && e.ci_high <= 1.0,
                "{e:?}"
            );
        }
    }
}

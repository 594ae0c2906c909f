//! The seeded random numbers of a run or a rollout: one generator each,
//! seeded from the run seed and an index ([`prospect_plan_core::derive_seed`]),
//! never from the operating system, so that the same seed gives the same
//! result on any number of threads.

use rand::{RngExt as _, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded random number generator with the few draws the domain needs.
#[derive(Debug, Clone)]
pub struct Rng(ChaCha8Rng);

impl Rng {
    /// A generator seeded with `seed`.
    ///
    /// ```
    /// use prospect_fetch_deliver::random::Rng;
    /// let (mut a, mut b) = (Rng::new(3), Rng::new(3));
    /// assert_eq!(a.uniform(0.0, 1.0), b.uniform(0.0, 1.0));
    /// ```
    pub fn new(seed: u64) -> Rng {
        Rng(ChaCha8Rng::seed_from_u64(seed))
    }

    /// A raw 64-bit draw (e.g. to seed an IK solve).
    pub fn next_u64(&mut self) -> u64 {
        self.0.random::<u64>()
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.0.random::<f64>()
    }

    /// Normal with mean 0 and standard deviation `sigma` (Box–Muller).
    pub fn normal(&mut self, sigma: f64) -> f64 {
        if sigma == 0.0 {
            return 0.0;
        }
        let u1: f64 = 1.0 - self.0.random::<f64>(); // (0, 1]
        let u2 = self.0.random::<f64>();
        sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// `true` with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.0.random::<f64>() < p
    }

    /// Uniform index in `0..n` (`n > 0`).
    pub fn index(&mut self, n: usize) -> usize {
        if n <= 1 { 0 } else { self.0.random_range(0..n) }
    }

    /// Shuffles `items` in place (Fisher–Yates).
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = self.index(i + 1);
            items.swap(i, j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_has_the_right_spread() {
        let mut r = Rng::new(1);
        let xs: Vec<f64> = (0..20_000).map(|_| r.normal(0.03)).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64).sqrt();
        assert!(mean.abs() < 0.001, "{mean}");
        assert!((sd - 0.03).abs() < 0.001, "{sd}");
    }

    #[test]
    fn shuffle_is_a_permutation() {
        let mut r = Rng::new(2);
        let mut v: Vec<u32> = (0..10).collect();
        r.shuffle(&mut v);
        let mut s = v.clone();
        s.sort();
        assert_eq!(s, (0..10).collect::<Vec<_>>());
    }
}

//! Benchmark building blocks, shared by `cargo bench` (crates/world/benches)
//! and `prospect bench --json`: seeded random configurations within the
//! joint limits, and timers for collision checks and forks that report the
//! median, mean and 99th percentile in microseconds.

use std::time::Instant;

use crate::collision::{CollisionQuery, CollisionScratch};
use crate::error::WorldError;
use crate::robot::Robot;
use crate::world::World;

/// Timing statistics in microseconds.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timing {
    /// Median.
    pub median_us: f64,
    /// Mean.
    pub mean_us: f64,
    /// 99th percentile.
    pub p99_us: f64,
    /// Number of samples.
    pub samples: usize,
}

impl Timing {
    /// Statistics of `samples` (microseconds).
    pub fn of(mut samples: Vec<f64>) -> Timing {
        if samples.is_empty() {
            return Timing::default();
        }
        samples.sort_by(f64::total_cmp);
        let n = samples.len();
        Timing {
            median_us: samples[n / 2],
            mean_us: samples.iter().sum::<f64>() / n as f64,
            p99_us: samples[((n as f64 * 0.99) as usize).min(n - 1)],
            samples: n,
        }
    }
}

/// `n` seeded random configurations of `robot`: every variable uniform
/// within its limits (continuous joints in [−π, π]); variables not in
/// `vary` (tree variable indices; all when empty) keep the default value.
pub fn random_configurations(robot: &Robot, n: usize, seed: u64, vary: &[usize]) -> Vec<Vec<f64>> {
    let vars = robot.model().tree().variables();
    let mut rng = SplitMix(seed);
    (0..n)
        .map(|_| {
            let mut q = robot.default_configuration().to_vec();
            for (i, v) in vars.iter().enumerate() {
                if !vary.is_empty() && !vary.contains(&i) {
                    continue;
                }
                let (lo, hi) = v
                    .limits
                    .map_or((-std::f64::consts::PI, std::f64::consts::PI), |l| {
                        (l.lower, l.upper)
                    });
                q[i] = lo + (hi - lo) * rng.next_f64();
            }
            q
        })
        .collect()
}

/// Times `query` on `world` with each configuration of `configs` (the base
/// and objects as in `world`), `repeats` runs each. Returns the timing of
/// one check and the share of configurations that collide.
pub fn time_collision(
    world: &World,
    configs: &[Vec<f64>],
    query: &CollisionQuery,
    repeats: usize,
) -> Result<(Timing, f64), WorldError> {
    let mut w = world.fork();
    let mut scratch: CollisionScratch = world.statics().scratch();
    let mut samples = Vec::with_capacity(configs.len());
    let mut hits = 0usize;
    let repeats = repeats.max(1);
    for q in configs {
        let mut state = w.state().clone();
        state.q.clone_from(q);
        w.set_state(state)?;
        if w.check(&mut scratch, query)? {
            hits += 1;
        }
        let t = Instant::now();
        for _ in 0..repeats {
            std::hint::black_box(w.check(&mut scratch, query)?);
        }
        samples.push(t.elapsed().as_secs_f64() * 1e6 / repeats as f64);
    }
    Ok((
        Timing::of(samples),
        hits as f64 / configs.len().max(1) as f64,
    ))
}

/// Times [`World::fork`] of `world`: `rounds` rounds of `per_round` forks.
pub fn time_fork(world: &World, rounds: usize, per_round: usize) -> Timing {
    let per_round = per_round.max(1);
    let samples = (0..rounds)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..per_round {
                std::hint::black_box(std::hint::black_box(world).fork());
            }
            t.elapsed().as_secs_f64() * 1e6 / per_round as f64
        })
        .collect();
    Timing::of(samples)
}

/// A tiny seeded generator (SplitMix64): reproducible, no dependency.
#[derive(Debug, Clone)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

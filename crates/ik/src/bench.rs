//! Reusable benchmark suites: seeded random reachable targets and the
//! statistics of IK, FK and Jacobian timings, as `cargo bench` and
//! `prospect bench --json` report them.
//!
//! ```
//! use prospect_ik::bench::{ik_suite, random_targets};
//! use prospect_ik::{IkConfig, JointKind, JointLimits, JointSpec, KinematicTree, LinkSpec, Pose};
//! use nalgebra::{Unit, Vector3};
//!
//! let z = Unit::new_normalize(Vector3::z());
//! let lim = Some(JointLimits { lower: -2.0, upper: 2.0 });
//! let tree = KinematicTree::new(vec![
//!     LinkSpec::root("base"),
//!     LinkSpec::child("a", "base", JointSpec::movable("j0", JointKind::Revolute, Pose::identity(), z, lim)),
//!     LinkSpec::child("tool", "a", JointSpec::fixed("t", Pose::translation(0.5, 0.0, 0.0))),
//! ])?;
//! let chain = tree.chain("base", "tool")?;
//! let targets = random_targets(&chain, 50, 7);
//! let stats = ik_suite(&chain, &targets, &[0.0], &IkConfig::default())?;
//! assert_eq!(stats.success_rate, 1.0);
//! # Ok::<(), prospect_ik::IkError>(())
//! ```

use std::hint::black_box;
use std::time::Instant;

use crate::chain::Chain;
use crate::error::IkError;
use crate::math::{Pose, Real};
use crate::residual::pose_error;
use crate::rng::SplitMix64;
use crate::solver::{IkConfig, IkWorkspace, solve_with};

/// A reachable IK target: the tip pose of a configuration within limits.
#[derive(Debug, Clone, PartialEq)]
pub struct IkTarget {
    /// The configuration the target was made from (one of its solutions).
    pub q: Vec<Real>,
    /// The tip pose of `q`, in the chain's root frame.
    pub pose: Pose,
}

/// A configuration drawn uniformly within the chain's limits (continuous
/// joints in [−π, π)).
pub fn random_configuration(chain: &Chain, rng: &mut SplitMix64) -> Vec<Real> {
    let mut q = vec![0.0; chain.dof()];
    let zero = vec![0.0; chain.dof()];
    crate::solver::random_configuration_into(chain, rng, &zero, &mut q);
    q
}

/// `count` seeded random reachable targets: the tip poses of
/// configurations drawn by [`random_configuration`].
pub fn random_targets(chain: &Chain, count: usize, seed: u64) -> Vec<IkTarget> {
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            let q = random_configuration(chain, &mut rng);
            let pose = chain.fk(&q);
            IkTarget { q, pose }
        })
        .collect()
}

/// Statistics of one IK suite. Times are wall-clock microseconds per solve,
/// failures included.
#[derive(Debug, Clone, PartialEq)]
pub struct IkStats {
    /// Number of targets.
    pub count: usize,
    /// Solves that met both tolerances inside the limits (checked
    /// independently of the solver's own report).
    pub successes: usize,
    /// `successes / count`.
    pub success_rate: Real,
    /// Median solve time (µs).
    pub median_us: Real,
    /// Mean solve time (µs).
    pub mean_us: Real,
    /// 99th-percentile solve time (µs, nearest rank).
    pub p99_us: Real,
    /// Slowest solve (µs).
    pub max_us: Real,
    /// Mean iterations per solve.
    pub mean_iterations: Real,
    /// Mean random restarts per solve.
    pub mean_restarts: Real,
}

/// Solves every target from `q0` with `config` on the calling thread, times
/// each solve and checks each answer with [`Chain::fk`] against the
/// config's tolerances and the limits.
pub fn ik_suite(
    chain: &Chain,
    targets: &[IkTarget],
    q0: &[Real],
    config: &IkConfig,
) -> Result<IkStats, IkError> {
    chain.check_q(q0)?;
    let mut ws = IkWorkspace::new(chain.dof());
    let mut times = Vec::with_capacity(targets.len());
    let (mut successes, mut iterations, mut restarts) = (0, 0, 0);
    for t in targets {
        let start = Instant::now();
        let result = solve_with(chain, black_box(&t.pose), q0, config, &mut ws);
        times.push(start.elapsed().as_secs_f64() * 1e6);
        match result {
            Ok(sol) => {
                iterations += sol.iterations;
                restarts += sol.restarts;
                let (p, o) = pose_error(&chain.fk(&sol.q), &t.pose);
                if p <= config.position_tolerance
                    && o <= config.orientation_tolerance
                    && chain.within_limits(&sol.q)
                {
                    successes += 1;
                }
            }
            Err(IkError::NotConverged {
                iterations: i,
                restarts: r,
                ..
            }) => {
                iterations += i;
                restarts += r;
            }
            Err(e) => return Err(e),
        }
    }
    let n = targets.len().max(1) as Real;
    times.sort_by(Real::total_cmp);
    Ok(IkStats {
        count: targets.len(),
        successes,
        success_rate: successes as Real / n,
        median_us: percentile(&times, 0.5),
        mean_us: times.iter().sum::<Real>() / n,
        p99_us: percentile(&times, 0.99),
        max_us: times.last().copied().unwrap_or(0.0),
        mean_iterations: iterations as Real / n,
        mean_restarts: restarts as Real / n,
    })
}

/// Nearest-rank percentile of sorted samples (0 when empty).
fn percentile(sorted: &[Real], p: Real) -> Real {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = (p * sorted.len() as Real).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// Mean time (µs) of one [`Chain::fk`] over `rounds` passes over `configs`.
pub fn fk_us(chain: &Chain, configs: &[Vec<Real>], rounds: usize) -> Real {
    let start = Instant::now();
    for _ in 0..rounds {
        for q in configs {
            black_box(chain.fk(black_box(q)));
        }
    }
    per_call_us(start, rounds * configs.len())
}

/// Mean time (µs) of one [`Chain::jacobian`] (the pass computes the tip
/// frame and the 6×N Jacobian) over `rounds` passes over `configs`.
pub fn jacobian_us(chain: &Chain, configs: &[Vec<Real>], rounds: usize) -> Result<Real, IkError> {
    let mut jac = chain.jacobian_buffer();
    let start = Instant::now();
    for _ in 0..rounds {
        for q in configs {
            black_box(chain.jacobian(black_box(q), &mut jac)?);
        }
    }
    Ok(per_call_us(start, rounds * configs.len()))
}

fn per_call_us(start: Instant, calls: usize) -> Real {
    start.elapsed().as_secs_f64() * 1e6 / calls.max(1) as Real
}

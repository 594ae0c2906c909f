//! The IK suite of the PR2 right arm as `prospect bench --json` reports it:
//! 1000 seeded random reachable targets (tool poses of random
//! configurations within limits), each solved from the park pose on one
//! thread; prints success rate, median, mean and p99 per solve.
//!
//! `cargo bench -p prospect-ik --bench ik_suite`

use prospect_ik::IkConfig;
use prospect_ik::bench::{ik_suite, random_targets};

#[path = "../tests/pr2_fixture.rs"]
mod pr2_fixture;

/// Targets of the suite and seed of their generator.
const TARGETS: usize = 1000;
const TARGET_SEED: u64 = 2024;

fn main() {
    // `cargo bench` passes `--bench`; any other argument is ignored.
    let chain = pr2_fixture::right_arm();
    let targets = random_targets(&chain, TARGETS, TARGET_SEED);
    let config = IkConfig::default();
    // Warm caches and clocks, then measure a few rounds: on a shared
    // machine single rounds vary; the solves themselves are deterministic.
    let _ = ik_suite(&chain, &targets, &pr2_fixture::PARK, &config);
    for _ in 0..ROUNDS {
        report(ik_suite(&chain, &targets, &pr2_fixture::PARK, &config));
    }
}

/// Rounds of the suite.
const ROUNDS: usize = 5;

fn report(stats: Result<prospect_ik::bench::IkStats, prospect_ik::IkError>) {
    match stats {
        Ok(s) => println!(
            "ik_suite: PR2 right arm, {} targets (seed {TARGET_SEED}) from the park pose: \
             success {:.1}%, median {:.2} µs, mean {:.2} µs, p99 {:.2} µs, max {:.1} µs; \
             {:.1} iterations and {:.2} restarts per solve",
            s.count,
            100.0 * s.success_rate,
            s.median_us,
            s.mean_us,
            s.p99_us,
            s.max_us,
            s.mean_iterations,
            s.mean_restarts
        ),
        Err(e) => println!("ik_suite failed: {e}"),
    }
}

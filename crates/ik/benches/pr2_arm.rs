//! Speed of the PR2 right arm (torso_lift_link → r_gripper_tool_frame):
//! tool FK (`fk_tool_us`), the pass computing FK and the 6×7 Jacobian
//! (`jacobian_us`), and IK on 1000 seeded random reachable targets solved
//! from the park pose.
//!
//! `cargo bench -p prospect-ik --bench pr2_arm`
//!
//! The distribution of IK solve times (median, p99) is printed by the
//! `ik_suite` bench; `ik_solve` here gives divan's view of the mean.

use std::hint::black_box;

use prospect_ik::bench::{IkTarget, random_targets};
use prospect_ik::{Chain, IkConfig, IkWorkspace, solve_with};

#[path = "../tests/pr2_fixture.rs"]
mod pr2_fixture;

/// Targets of the suite and seed of their generator.
const TARGETS: usize = 1000;
const TARGET_SEED: u64 = 2024;

fn setup() -> (Chain, Vec<IkTarget>) {
    let chain = pr2_fixture::right_arm();
    let targets = random_targets(&chain, TARGETS, TARGET_SEED);
    (chain, targets)
}

fn main() {
    divan::main();
}

/// The next index of a cycle over `n` items (no division on the hot path).
#[inline(always)]
fn next(i: &mut usize, n: usize) -> usize {
    *i += 1;
    if *i == n {
        *i = 0;
    }
    *i
}

#[divan::bench(sample_count = 1000, sample_size = 100)]
fn fk_tool(bencher: divan::Bencher) {
    let (chain, targets) = setup();
    let qs: Vec<[f64; 7]> = targets
        .iter()
        .filter_map(|t| t.q.as_slice().try_into().ok())
        .collect();
    let mut i = 0;
    bencher.bench_local(|| chain.fk(black_box(&qs[next(&mut i, qs.len())])));
}

/// `jacobian_us`: one pass computing the tip frame and the 6×7 Jacobian.
#[divan::bench(sample_count = 1000, sample_size = 100)]
fn jacobian(bencher: divan::Bencher) {
    let (chain, targets) = setup();
    let qs: Vec<[f64; 7]> = targets
        .iter()
        .filter_map(|t| t.q.as_slice().try_into().ok())
        .collect();
    let mut jac = chain.jacobian_buffer();
    let mut i = 0;
    bencher.bench_local(|| {
        let r = chain.jacobian(black_box(&qs[next(&mut i, qs.len())]), &mut jac);
        black_box(&jac);
        r
    });
}

/// The same pass, also converting the tip frame to a [`prospect_ik::Pose`].
#[divan::bench(sample_count = 1000, sample_size = 100)]
fn fk_and_jacobian(bencher: divan::Bencher) {
    let (chain, targets) = setup();
    let qs: Vec<[f64; 7]> = targets
        .iter()
        .filter_map(|t| t.q.as_slice().try_into().ok())
        .collect();
    let mut jac = chain.jacobian_buffer();
    let mut i = 0;
    bencher.bench_local(|| {
        let tip = chain.fk_and_jacobian(black_box(&qs[next(&mut i, qs.len())]), &mut jac);
        black_box(&jac);
        tip
    });
}

/// Mean over the targets (the `ik_suite` bench gives the distribution).
#[divan::bench(sample_count = 200, sample_size = 10)]
fn ik_solve(bencher: divan::Bencher) {
    let (chain, targets) = setup();
    let config = IkConfig::default();
    let mut ws = IkWorkspace::new(chain.dof());
    let mut i = 0;
    bencher.bench_local(|| {
        let t = &targets[next(&mut i, targets.len())];
        solve_with(
            &chain,
            black_box(&t.pose),
            &pr2_fixture::PARK,
            &config,
            &mut ws,
        )
    });
}

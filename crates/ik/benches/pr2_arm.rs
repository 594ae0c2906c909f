//! Speed of the PR2 right arm (torso_lift_link → r_gripper_tool_frame):
//! tool FK, FK plus the 6×7 Jacobian, and IK on 1000 seeded random reachable
//! targets solved from the park pose.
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

#[divan::bench]
fn fk_tool(bencher: divan::Bencher) {
    let (chain, targets) = setup();
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) % targets.len();
        chain.fk(black_box(&targets[i].q))
    });
}

#[divan::bench]
fn fk_and_jacobian(bencher: divan::Bencher) {
    let (chain, targets) = setup();
    let mut jac = chain.jacobian_buffer();
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) % targets.len();
        let tip = chain.jacobian(black_box(&targets[i].q), &mut jac);
        black_box(&jac);
        tip
    });
}

/// Mean over the targets (the suite above gives the distribution).
#[divan::bench]
fn ik_solve(bencher: divan::Bencher) {
    let (chain, targets) = setup();
    let config = IkConfig::default();
    let mut ws = IkWorkspace::new(chain.dof());
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) % targets.len();
        solve_with(
            &chain,
            black_box(&targets[i].pose),
            &pr2_fixture::PARK,
            &config,
            &mut ws,
        )
    });
}

//! IK round trips on the PR2 arm, limits, determinism, budgets and bad input.

use crate::pr2_fixture::{PARK, right_arm};
use prospect_ik::bench::{ik_suite, random_targets};
use prospect_ik::{IkConfig, IkError, IkWorkspace, Pose, pose_error, solve, solve_with};
use std::f64::consts::PI;
use std::time::{Duration, Instant};

#[test]
fn round_trips_on_random_reachable_targets() {
    let chain = right_arm();
    let config = IkConfig::default();
    let mut ws = IkWorkspace::new(7);
    for t in random_targets(&chain, 300, 1) {
        let sol = solve_with(&chain, &t.pose, &PARK, &config, &mut ws).unwrap();
        assert!(chain.within_limits(&sol.q), "{:?}", sol.q);
        let (p, o) = pose_error(&chain.fk(&sol.q), &t.pose);
        assert!(p <= 1e-5 && o <= 1e-5, "{p:e} {o:e}");
        assert!((p - sol.position_error).abs() < 1e-12 && (o - sol.orientation_error).abs() < 1e-9);
        for i in [4, 6] {
            assert!(
                (sol.q[i] - PARK[i]).abs() <= PI,
                "continuous joints wrapped near the seed"
            );
        }
    }
}

#[test]
fn suite_statistics_are_consistent() {
    let chain = right_arm();
    let targets = random_targets(&chain, 100, 9);
    assert_eq!(
        targets,
        random_targets(&chain, 100, 9),
        "targets are seeded"
    );
    for t in &targets {
        assert!(chain.within_limits(&t.q));
        assert_eq!(chain.fk(&t.q), t.pose);
    }
    let stats = ik_suite(&chain, &targets, &PARK, &IkConfig::default()).unwrap();
    assert_eq!(stats.count, 100);
    assert_eq!(stats.successes, 100);
    assert_eq!(stats.success_rate, 1.0);
    assert!(stats.median_us <= stats.p99_us && stats.p99_us <= stats.max_us);
    assert!(stats.mean_iterations >= 1.0);
}

#[test]
fn same_seed_same_answer() {
    let chain = right_arm();
    for t in random_targets(&chain, 30, 2) {
        let a = solve(&chain, &t.pose, &PARK, &IkConfig::default()).unwrap();
        let b = solve(&chain, &t.pose, &PARK, &IkConfig::default()).unwrap();
        assert_eq!(a, b);
    }
    // A target that needs restarts depends on the seed, deterministically.
    let unreachable = Pose::translation(0.9, 0.5, 0.4);
    let config = |seed| IkConfig {
        seed,
        max_restarts: 5,
        ..IkConfig::default()
    };
    let a = solve(&chain, &unreachable, &PARK, &config(1)).unwrap_err();
    assert_eq!(
        a,
        solve(&chain, &unreachable, &PARK, &config(1)).unwrap_err()
    );
}

#[test]
fn unreachable_targets_report_the_best_residual() {
    let chain = right_arm();
    let far = Pose::translation(3.0, 0.0, 0.0);
    assert!(!chain.may_reach(&far));
    let config = IkConfig {
        max_restarts: 3,
        ..IkConfig::default()
    };
    match solve(&chain, &far, &PARK, &config) {
        Err(IkError::NotConverged {
            position_error,
            iterations,
            restarts,
            best_q,
            ..
        }) => {
            assert!((3.0 - 1.001 - 0.188 - 1e-9..3.0).contains(&position_error));
            assert_eq!(restarts, 3);
            assert!(iterations >= 4);
            assert!(chain.within_limits(&best_q));
            let (p, _) = pose_error(&chain.fk(&best_q), &far);
            assert!((p - position_error).abs() < 1e-9);
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn time_budget_stops_the_restarts() {
    let chain = right_arm();
    let far = Pose::translation(3.0, 0.0, 0.0);
    let config = IkConfig {
        max_restarts: usize::MAX,
        time_budget: Some(Duration::from_millis(5)),
        ..IkConfig::default()
    };
    let start = Instant::now();
    assert!(matches!(
        solve(&chain, &far, &PARK, &config),
        Err(IkError::NotConverged { .. })
    ));
    assert!(start.elapsed() < Duration::from_millis(500));
}

#[test]
fn seeds_outside_the_limits_are_clamped() {
    let chain = right_arm();
    let target = chain.fk(&[-0.5, 0.2, -1.0, -1.0, 0.3, -0.5, 0.1]);
    let q0 = [5.0, 5.0, 5.0, 5.0, 0.0, 5.0, 0.0];
    let sol = solve(&chain, &target, &q0, &IkConfig::default()).unwrap();
    assert!(chain.within_limits(&sol.q));
}

#[test]
fn bad_input_is_an_error() {
    let chain = right_arm();
    let target = chain.fk(&PARK);
    let c = IkConfig::default();
    assert!(matches!(
        solve(&chain, &target, &PARK[..3], &c),
        Err(IkError::DimensionMismatch {
            what: "q",
            expected: 7,
            actual: 3
        })
    ));
    let mut q = PARK;
    q[0] = f64::NAN;
    assert!(matches!(
        solve(&chain, &target, &q, &c),
        Err(IkError::NonFinite { .. })
    ));
    let mut nan_target = target;
    nan_target.translation.y = f64::INFINITY;
    assert_eq!(
        solve(&chain, &nan_target, &PARK, &c),
        Err(IkError::NonFinite {
            what: "target pose".into()
        })
    );
    for bad in [
        IkConfig {
            position_tolerance: 0.0,
            ..IkConfig::default()
        },
        IkConfig {
            orientation_tolerance: f64::NAN,
            ..IkConfig::default()
        },
        IkConfig {
            max_iterations: 0,
            ..IkConfig::default()
        },
        IkConfig {
            damping: -1.0,
            ..IkConfig::default()
        },
        IkConfig {
            stall_factor: 0.0,
            ..IkConfig::default()
        },
    ] {
        assert!(matches!(
            solve(&chain, &target, &PARK, &bad),
            Err(IkError::InvalidConfig(_))
        ));
    }
}

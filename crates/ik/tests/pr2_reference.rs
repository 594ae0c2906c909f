//! The PR2 right arm against Pinocchio: tool-frame FK (≤ 1e-9) and the 6×7
//! Jacobian (≤ 1e-8) on the configurations of
//! `data/pr2_right_arm_pinocchio.txt`, written by `pinocchio_reference.py`.

use crate::pr2_fixture::{PARK, ROOT, TIP, right_arm, right_arm_tree};
use nalgebra::Matrix3;
use prospect_ik::Pose;

const DATA: &str = include_str!("data/pr2_right_arm_pinocchio.txt");

struct Sample {
    q: Vec<f64>,
    /// `[R | t]` row by row.
    pose: Vec<f64>,
    /// 6×7, row by row.
    jacobian: Vec<f64>,
}

fn samples() -> Vec<Sample> {
    DATA.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            assert_eq!(v.len(), 7 + 12 + 42);
            Sample {
                q: v[..7].to_vec(),
                pose: v[7..19].to_vec(),
                jacobian: v[19..].to_vec(),
            }
        })
        .collect()
}

fn max_pose_deviation(pose: &Pose, reference: &[f64]) -> f64 {
    let r = pose.rotation.to_rotation_matrix();
    let t = pose.translation.vector;
    let mut worst: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            worst = worst.max((r[(i, j)] - reference[4 * i + j]).abs());
        }
        worst = worst.max((t[i] - reference[4 * i + 3]).abs());
    }
    worst
}

#[test]
fn tool_fk_matches_pinocchio() {
    let chain = right_arm();
    let samples = samples();
    assert_eq!(samples.len(), 100);
    let worst = samples
        .iter()
        .map(|s| max_pose_deviation(&chain.fk(&s.q), &s.pose))
        .fold(0.0, f64::max);
    assert!(worst <= 1e-9, "worst FK deviation {worst:e}");
}

#[test]
fn jacobian_matches_pinocchio() {
    let chain = right_arm();
    let mut jac = chain.jacobian_buffer();
    let mut worst: f64 = 0.0;
    for s in samples() {
        let tip = chain.fk_and_jacobian(&s.q, &mut jac).unwrap();
        assert!(max_pose_deviation(&tip, &s.pose) <= 1e-9);
        for i in 0..6 {
            for j in 0..7 {
                worst = worst.max((jac[(i, j)] - s.jacobian[7 * i + j]).abs());
            }
        }
    }
    assert!(worst <= 1e-8, "worst Jacobian deviation {worst:e}");
}

#[test]
fn fk_all_agrees_with_the_chain_and_pinocchio() {
    let tree = right_arm_tree();
    let chain = tree.chain(ROOT, TIP).unwrap();
    let tip = tree.link_index(TIP).unwrap();
    let mut poses = vec![Pose::identity(); tree.link_count()];
    for s in samples() {
        // Tree variables are in tree order; map the chain's q onto them.
        let mut q = vec![0.0; tree.variables().len()];
        for (i, &v) in chain.tree_variables().iter().enumerate() {
            q[v] = s.q[i];
        }
        tree.fk_all(&q, &Pose::identity(), &mut poses).unwrap();
        assert!(max_pose_deviation(&poses[tip], &s.pose) <= 1e-9);
    }
}

#[test]
fn park_pose_is_tucked_and_zero_pose_is_stretched() {
    let chain = right_arm();
    let zero = chain.fk(&[0.0; 7]);
    assert!((zero.translation.vector - nalgebra::Vector3::new(1.001, -0.188, 0.0)).norm() < 1e-12);
    assert!(
        (zero.rotation.to_rotation_matrix().matrix() - Matrix3::identity())
            .abs()
            .max()
            < 1e-15
    );
    let park = chain.fk(&PARK);
    assert!((park.translation.vector - chain.reach_center()).norm() < 0.5);
}

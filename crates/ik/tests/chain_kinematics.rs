//! FK against hand-computed poses, the Jacobian against finite differences,
//! reach bounds, input checks and thread safety of chains.

use crate::pr2_fixture::{PARK, right_arm};
use nalgebra::{Unit, Vector3};
use prospect_ik::bench::random_configuration;
use prospect_ik::rng::SplitMix64;
use prospect_ik::{
    Chain, IkError, JointKind, JointLimits, JointSpec, KinematicTree, LinkSpec, MimicSpec, Pose,
    Rotation,
};
use std::f64::consts::FRAC_PI_2;

fn unit(x: f64, y: f64, z: f64) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::new(x, y, z))
}

/// A chain with everything the fast paths special-case: negative and
/// oblique axes, rotated origins, a prismatic joint, fixed joints between
/// movable ones and a mimic joint following an earlier joint.
fn odd_tree() -> KinematicTree {
    let lim = |lower, upper| Some(JointLimits { lower, upper });
    let rotated = |x, y, z, r, p, yw| {
        Pose::from_parts(
            nalgebra::Translation3::new(x, y, z),
            Rotation::from_euler_angles(r, p, yw),
        )
    };
    let mut mimic = JointSpec::movable(
        "m",
        JointKind::Revolute,
        rotated(0.1, 0.0, 0.05, 0.0, 0.3, 0.0),
        unit(0.0, 0.0, -1.0),
        None,
    );
    mimic.mimic = Some(MimicSpec {
        master: "a".into(),
        multiplier: -0.7,
        offset: 0.2,
    });
    KinematicTree::new(vec![
        LinkSpec::child(
            "l4",
            "l3",
            JointSpec::movable(
                "d",
                JointKind::Continuous,
                rotated(0.0, 0.2, 0.1, 0.2, -0.1, 0.4),
                unit(0.3, -0.5, 0.8),
                None,
            ),
        ),
        LinkSpec::root("base"),
        LinkSpec::child(
            "l1",
            "base",
            JointSpec::movable(
                "a",
                JointKind::Revolute,
                rotated(0.1, 0.0, 0.3, 0.1, 0.2, 0.3),
                unit(-1.0, 0.0, 0.0),
                lim(-2.0, 2.0),
            ),
        ),
        LinkSpec::child(
            "f1",
            "l1",
            JointSpec::fixed("fa", rotated(0.2, 0.1, 0.0, 0.0, 0.0, 0.5)),
        ),
        LinkSpec::child(
            "l2",
            "f1",
            JointSpec::movable(
                "b",
                JointKind::Prismatic,
                rotated(0.3, 0.0, 0.0, 0.0, 0.0, 0.0),
                unit(0.0, 1.0, 0.0),
                lim(-0.1, 0.4),
            ),
        ),
        LinkSpec::child("l3", "l2", mimic),
        LinkSpec::child(
            "f2",
            "l4",
            JointSpec::fixed("fb", rotated(0.05, 0.0, 0.12, 0.5, 0.0, 0.0)),
        ),
        LinkSpec::child(
            "tool",
            "f2",
            JointSpec::fixed("fc", Pose::translation(0.0, 0.0, 0.1)),
        ),
    ])
    .unwrap()
}

/// The tip pose by composing the specs of the tree, link by link.
fn reference_tip(tree: &KinematicTree, q_tree: &[f64], tip: usize) -> Pose {
    let mut path = vec![];
    let mut l = tip;
    while let Some(p) = tree.parent(l) {
        path.push(l);
        l = p;
    }
    path.reverse();
    let mut pose = Pose::identity();
    for l in path {
        let j = tree.joint(l).unwrap();
        let value = |name: &str| q_tree[tree.variable_index(name).unwrap()];
        let v = match (&j.mimic, j.kind) {
            (_, JointKind::Fixed) => 0.0,
            (Some(m), _) => m.multiplier * value(&m.master) + m.offset,
            (None, _) => value(&j.name),
        };
        let motion = match j.kind {
            JointKind::Prismatic => {
                Pose::from_parts((j.axis.into_inner() * v).into(), Rotation::identity())
            }
            JointKind::Fixed => Pose::identity(),
            _ => Pose::from_parts(
                nalgebra::Translation3::identity(),
                Rotation::from_axis_angle(&j.axis, v),
            ),
        };
        pose = pose * j.origin * motion;
    }
    pose
}

fn chain_q_to_tree(chain: &Chain, tree: &KinematicTree, q: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; tree.variables().len()];
    for (i, &v) in chain.tree_variables().iter().enumerate() {
        out[v] = q[i];
    }
    out
}

#[test]
fn planar_arm_fk_by_hand() {
    let z = unit(0.0, 0.0, 1.0);
    let tree = KinematicTree::new(vec![
        LinkSpec::root("base"),
        LinkSpec::child(
            "a",
            "base",
            JointSpec::movable("j0", JointKind::Continuous, Pose::identity(), z, None),
        ),
        LinkSpec::child(
            "b",
            "a",
            JointSpec::movable(
                "j1",
                JointKind::Continuous,
                Pose::translation(1.0, 0.0, 0.0),
                z,
                None,
            ),
        ),
        LinkSpec::child(
            "tool",
            "b",
            JointSpec::fixed("t", Pose::translation(0.5, 0.0, 0.0)),
        ),
    ])
    .unwrap();
    let chain = tree.chain("base", "tool").unwrap();
    let tip = chain.fk(&[FRAC_PI_2, -FRAC_PI_2]);
    assert!((tip.translation.vector - Vector3::new(0.5, 1.0, 0.0)).norm() < 1e-15);
    assert!(tip.rotation.angle() < 1e-15);
    let tip = chain.fk(&[0.3, 0.4]);
    let expected = Vector3::new(
        0.3f64.cos() + 0.5 * 0.7f64.cos(),
        0.3f64.sin() + 0.5 * 0.7f64.sin(),
        0.0,
    );
    assert!((tip.translation.vector - expected).norm() < 1e-15);
    assert!((tip.rotation.angle() - 0.7).abs() < 1e-14);
    assert_eq!(chain.max_reach(), 1.5);
}

#[test]
fn odd_chain_fk_matches_composed_specs() {
    let tree = odd_tree();
    let chain = tree.chain("base", "tool").unwrap();
    assert_eq!(chain.dof(), 3, "a, b and d; m mimics a");
    assert_eq!(chain.joint_names().collect::<Vec<_>>(), ["a", "b", "d"]);
    let tip = tree.link_index("tool").unwrap();
    let mut rng = SplitMix64::new(3);
    let mut poses = vec![Pose::identity(); tree.link_count()];
    for _ in 0..200 {
        let q = random_configuration(&chain, &mut rng);
        let qt = chain_q_to_tree(&chain, &tree, &q);
        let expected = reference_tip(&tree, &qt, tip);
        let got = chain.fk(&q);
        assert!(
            (got.to_homogeneous() - expected.to_homogeneous())
                .abs()
                .max()
                < 1e-14
        );
        let root = Pose::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
        tree.fk_all(&qt, &root, &mut poses).unwrap();
        assert!(
            ((root * expected).to_homogeneous() - poses[tip].to_homogeneous())
                .abs()
                .max()
                < 1e-14
        );
    }
}

/// Central differences of the tip pose: linear velocity of the tip and the
/// rotation vector of `R(q + h) R(q − h)ᵀ`, both in the root frame.
fn finite_difference_jacobian(chain: &Chain, q: &[f64]) -> nalgebra::Matrix6xX<f64> {
    let h = 1e-6;
    let mut jac = nalgebra::Matrix6xX::zeros(chain.dof());
    for i in 0..chain.dof() {
        let (mut a, mut b) = (q.to_vec(), q.to_vec());
        a[i] += h;
        b[i] -= h;
        let (pa, pb) = (chain.fk(&a), chain.fk(&b));
        let v = (pa.translation.vector - pb.translation.vector) / (2.0 * h);
        let w = (pa.rotation * pb.rotation.inverse()).scaled_axis() / (2.0 * h);
        for k in 0..3 {
            jac[(k, i)] = v[k];
            jac[(k + 3, i)] = w[k];
        }
    }
    jac
}

#[test]
fn jacobian_matches_finite_differences() {
    for chain in [right_arm(), odd_tree().chain("base", "tool").unwrap()] {
        let mut rng = SplitMix64::new(11);
        let mut jac = chain.jacobian_buffer();
        for _ in 0..200 {
            let q = random_configuration(&chain, &mut rng);
            let tip = chain.fk_and_jacobian(&q, &mut jac).unwrap();
            assert_eq!(tip, chain.fk(&q));
            let fd = finite_difference_jacobian(&chain, &q);
            let err = (&jac - &fd).abs().max();
            assert!(err < 1e-8, "{}: {err:e}", chain.tip_link());
        }
    }
}

#[test]
fn sub_chains_and_tips_through_fixed_joints() {
    let tree = odd_tree();
    // A chain may end at a frame reached through fixed joints only.
    let c = tree.chain("l4", "tool").unwrap();
    assert_eq!(c.dof(), 0);
    let mut empty = c.jacobian_buffer();
    assert_eq!(c.fk_and_jacobian(&[], &mut empty).unwrap(), c.fk(&[]));
    let expected = Pose::from_parts(
        nalgebra::Translation3::new(0.05, 0.0, 0.12),
        Rotation::from_euler_angles(0.5, 0.0, 0.0),
    ) * Pose::translation(0.0, 0.0, 0.1);
    assert!(
        (c.fk(&[]).to_homogeneous() - expected.to_homogeneous())
            .abs()
            .max()
            < 1e-15
    );
    let c = tree.chain("l1", "l4").unwrap();
    assert_eq!(
        c.joint_names().collect::<Vec<_>>(),
        ["b", "a", "d"],
        "the mimic's master joins the chain"
    );
    let same = tree.chain("l2", "l2").unwrap();
    assert_eq!(same.dof(), 0);
    assert_eq!(same.fk(&[]), Pose::identity());
}

#[test]
fn reach_bounds_every_configuration() {
    let chain = right_arm();
    assert!((chain.max_reach() - 1.001).abs() < 1e-12);
    assert!((chain.reach_center() - Vector3::new(0.0, -0.188, 0.0)).norm() < 1e-15);
    let mut rng = SplitMix64::new(5);
    for _ in 0..1000 {
        let q = random_configuration(&chain, &mut rng);
        assert!(chain.may_reach(&chain.fk(&q)));
    }
    assert!(!chain.may_reach(&Pose::translation(1.2, -0.188, 0.0)));
    assert!(
        chain.may_reach(&chain.fk(&[0.0; 7])),
        "fully stretched is on the boundary"
    );
}

/// The PR2 arm's wrist is where wrist flex and wrist roll meet, 18 cm
/// behind the tool frame and at most 0.821 m (0.1 + 0.4 + 0.321) from the
/// shoulder pan joint. The wrist test passes every pose the arm can have and
/// rejects a pose whose position is within the tool's reach but whose
/// orientation puts the wrist out of the wrist's reach.
#[test]
fn wrist_reach_bounds_every_configuration_and_uses_orientation() {
    let chain = right_arm();
    let w = *chain.wrist().unwrap();
    assert_eq!(w.first_joint, 5, "wrist flex");
    assert!((w.in_tip - Vector3::new(-0.18, 0.0, 0.0)).norm() < 1e-12);
    assert!((w.max_reach - 0.821).abs() < 1e-12);
    let mut rng = SplitMix64::new(6);
    for _ in 0..2000 {
        let q = random_configuration(&chain, &mut rng);
        let pose = chain.fk(&q);
        assert!(chain.may_reach(&pose), "{q:?}");
        assert!(chain.reach_excess(&pose) <= 0.0);
    }
    // 0.95 m straight out from the shoulder: within the tool's 1.001 m.
    let out = Vector3::new(0.95, -0.188, 0.0);
    let pointing_out = Pose::from_parts(out.into(), Rotation::identity());
    assert!(chain.may_reach(&pointing_out));
    // The same position with the tool pointing back at the shoulder puts
    // the wrist at 1.13 m.
    let pointing_back = Pose::from_parts(
        out.into(),
        Rotation::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI),
    );
    assert!(!chain.may_reach(&pointing_back));
    assert!((chain.reach_excess(&pointing_back) - (1.13 - 0.821)).abs() < 1e-9);
    // Without the wrist test only the tool's reach would be checked.
    assert!((pointing_back.translation.vector - chain.reach_center()).norm() < chain.max_reach());
}

/// A chain that ends in a prismatic joint has no wrist; one whose last
/// joint is revolute has at least that joint's origin as its wrist.
#[test]
fn wrist_of_chains_without_a_spherical_wrist() {
    let lim = Some(JointLimits {
        lower: -1.0,
        upper: 1.0,
    });
    let z = unit(0.0, 0.0, 1.0);
    let tree = KinematicTree::new(vec![
        LinkSpec::root("base"),
        LinkSpec::child(
            "a",
            "base",
            JointSpec::movable("j0", JointKind::Revolute, Pose::identity(), z, lim),
        ),
        LinkSpec::child(
            "b",
            "a",
            JointSpec::movable(
                "j1",
                JointKind::Revolute,
                Pose::translation(1.0, 0.0, 0.0),
                z,
                lim,
            ),
        ),
        LinkSpec::child(
            "c",
            "b",
            JointSpec::movable(
                "j2",
                JointKind::Prismatic,
                Pose::translation(0.5, 0.0, 0.0),
                unit(1.0, 0.0, 0.0),
                lim,
            ),
        ),
        LinkSpec::child(
            "tool",
            "b",
            JointSpec::fixed("t", Pose::translation(0.5, 0.0, 0.0)),
        ),
    ])
    .unwrap();
    assert!(tree.chain("base", "c").unwrap().wrist().is_none());
    let planar = tree.chain("base", "tool").unwrap();
    let w = *planar.wrist().unwrap();
    assert_eq!(w.first_joint, 1);
    assert!((w.in_tip - Vector3::new(-0.5, 0.0, 0.0)).norm() < 1e-12);
    assert!((w.max_reach - 1.0).abs() < 1e-12);
    // Tool at (1.5, 0) pointing along -x: the wrist would be at 2.0.
    let back = Pose::from_parts(
        nalgebra::Translation3::new(1.5, 0.0, 0.0),
        Rotation::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI),
    );
    assert!(!planar.may_reach(&back));
}

#[test]
fn bad_inputs_give_errors_not_panics() {
    let chain = right_arm();
    let mut jac = chain.jacobian_buffer();
    assert!(matches!(
        chain.try_fk(&PARK[..6]),
        Err(IkError::DimensionMismatch {
            what: "q",
            expected: 7,
            actual: 6
        })
    ));
    let mut q = PARK;
    q[3] = f64::NAN;
    assert_eq!(
        chain.try_fk(&q),
        Err(IkError::NonFinite {
            what: "q[3]".into()
        })
    );
    assert!(chain.fk(&PARK[..6]).translation.x.is_nan());
    assert!(chain.jacobian(&q, &mut jac).is_err());
    let mut small = nalgebra::Matrix6xX::zeros(3);
    assert!(matches!(
        chain.jacobian(&PARK, &mut small),
        Err(IkError::DimensionMismatch {
            expected: 7,
            actual: 3,
            ..
        })
    ));
    assert_eq!(chain.try_fk(&PARK).unwrap(), chain.fk(&PARK));
}

#[test]
fn chains_and_trees_are_send_and_sync() {
    fn shareable<T: Send + Sync + 'static>() {}
    shareable::<Chain>();
    shareable::<KinematicTree>();
    shareable::<IkError>();
    let chain = right_arm();
    let expected = chain.fk(&PARK);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| assert_eq!(chain.fk(&PARK), expected));
        }
    });
}

/// The subset FK writes the same poses as `fk_all` for the chosen links and
/// their movable ancestors (fixed joints folded into offsets), and nothing
/// else; the PR2 arm's tool and wrist need the arm's 7 joints and 2 frames.
#[test]
fn fk_subset_agrees_with_fk_all() {
    let root = Pose::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
    for tree in [odd_tree(), crate::pr2_fixture::right_arm_tree()] {
        let n = tree.link_count();
        let movable: Vec<usize> = (0..n)
            .filter(|&l| tree.joint(l).is_some_and(|j| j.kind.is_movable()))
            .collect();
        let mut rng = SplitMix64::new(11);
        for pick in [vec![n - 1], vec![0], (0..n).collect(), vec![1, n - 2]] {
            let subset = tree.fk_subset(&pick).unwrap();
            for l in 0..n {
                let expected = pick.contains(&l)
                    || (movable.contains(&l) && pick.iter().any(|&p| is_ancestor(&tree, l, p)));
                assert_eq!(subset.computes(l), expected, "link {l} of {pick:?}");
            }
            let (mut all, mut sub) = (vec![Pose::identity(); n], vec![Pose::identity(); n]);
            let sentinel = Pose::translation(9.0, 9.0, 9.0);
            for _ in 0..100 {
                let q: Vec<f64> = tree
                    .variables()
                    .iter()
                    .map(|v| {
                        v.limits
                            .map_or(rng.uniform(-3.0, 3.0), |l| rng.uniform(l.lower, l.upper))
                    })
                    .collect();
                sub.fill(sentinel);
                tree.fk_all(&q, &root, &mut all).unwrap();
                subset.fk(&q, &root, &mut sub).unwrap();
                for l in 0..n {
                    if subset.computes(l) {
                        let d = (all[l].to_homogeneous() - sub[l].to_homogeneous())
                            .abs()
                            .max();
                        assert!(d < 1e-13, "link {l}: {d:e}");
                    } else {
                        assert_eq!(sub[l], sentinel, "link {l} written");
                    }
                }
            }
        }
    }
    let tree = crate::pr2_fixture::right_arm_tree();
    let q = vec![0.0; tree.variables().len()];
    let mut out = vec![Pose::identity(); tree.link_count()];
    assert!(matches!(
        tree.fk_subset(&[tree.link_count()]),
        Err(IkError::UnknownLink(_))
    ));
    let subset = tree.fk_subset(&[1]).unwrap();
    assert!(matches!(
        subset.fk(&q[1..], &root, &mut out),
        Err(IkError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        subset.fk(&q, &root, &mut out[1..]),
        Err(IkError::DimensionMismatch { .. })
    ));
    let mut bad = q.clone();
    bad[0] = f64::NAN;
    assert!(matches!(
        subset.fk(&bad, &root, &mut out),
        Err(IkError::NonFinite { .. })
    ));
}

/// The one-link FK equals `fk_all`'s entry for every link, and checks its
/// inputs.
#[test]
fn fk_link_agrees_with_fk_all() {
    let root = Pose::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
    for tree in [odd_tree(), crate::pr2_fixture::right_arm_tree()] {
        let n = tree.link_count();
        let mut rng = SplitMix64::new(12);
        let mut all = vec![Pose::identity(); n];
        for _ in 0..100 {
            let q: Vec<f64> = tree
                .variables()
                .iter()
                .map(|v| {
                    v.limits
                        .map_or(rng.uniform(-3.0, 3.0), |l| rng.uniform(l.lower, l.upper))
                })
                .collect();
            tree.fk_all(&q, &root, &mut all).unwrap();
            for (l, expected) in all.iter().enumerate() {
                let one = tree.fk_link(&q, &root, l).unwrap();
                let d = (expected.to_homogeneous() - one.to_homogeneous())
                    .abs()
                    .max();
                assert!(d < 1e-13, "link {l}: {d:e}");
            }
        }
        let q = vec![0.0; tree.variables().len()];
        assert!(matches!(
            tree.fk_link(&q, &root, n),
            Err(IkError::UnknownLink(_))
        ));
        assert!(matches!(
            tree.fk_link(&q[1..], &root, n - 1),
            Err(IkError::DimensionMismatch { .. })
        ));
        let mut bad = q.clone();
        bad[0] = f64::NAN;
        assert!(matches!(
            tree.fk_link(&bad, &root, n - 1),
            Err(IkError::NonFinite { .. })
        ));
    }
}

fn is_ancestor(tree: &KinematicTree, a: usize, mut l: usize) -> bool {
    while let Some(p) = tree.parent(l) {
        if p == a {
            return true;
        }
        l = p;
    }
    false
}

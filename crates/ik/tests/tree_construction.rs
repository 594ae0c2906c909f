//! Building trees: any link order, variables, and every rejected input.

use crate::pr2_fixture::right_arm_links;
use nalgebra::{Unit, Vector3};
use prospect_ik::{
    IkError, JointKind, JointLimits, JointSpec, KinematicTree, LinkSpec, MimicSpec, Pose,
};

fn hinge(name: &str) -> JointSpec {
    JointSpec::movable(
        name,
        JointKind::Revolute,
        Pose::translation(0.1, 0.0, 0.0),
        Unit::new_normalize(Vector3::z()),
        Some(JointLimits {
            lower: -1.0,
            upper: 1.0,
        }),
    )
}

fn mimic(name: &str, master: &str) -> JointSpec {
    let mut j = hinge(name);
    j.mimic = Some(MimicSpec {
        master: master.into(),
        multiplier: 2.0,
        offset: 0.1,
    });
    j
}

#[test]
fn links_in_any_order_give_the_same_tree() {
    let forward = KinematicTree::new(right_arm_links()).unwrap();
    let mut links = right_arm_links();
    links.reverse();
    let backward = KinematicTree::new(links).unwrap();
    assert_eq!(
        forward.link_names().collect::<Vec<_>>(),
        backward.link_names().collect::<Vec<_>>()
    );
    assert_eq!(forward.link_name(0), Some("torso_lift_link"));
    assert_eq!(forward.root(), 0);
    let names: Vec<_> = forward
        .variables()
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(names.len(), 7, "fixed joints are no variables: {names:?}");
    assert_eq!(forward.variable_index("r_elbow_flex_joint"), Some(3));
    assert_eq!(forward.variable_index("r_forearm_joint"), None, "fixed");
    assert_eq!(forward.variables()[4].limits, None, "continuous");
    let elbow = forward.link_index("r_elbow_flex_link").unwrap();
    assert_eq!(
        forward.parent(elbow),
        forward.link_index("r_upper_arm_link")
    );
    assert_eq!(forward.joint(elbow).unwrap().name, "r_elbow_flex_joint");
    assert_eq!(forward.link_of_joint("r_elbow_flex_joint"), Some(elbow));
    assert_eq!(forward.parent(0), None);
}

#[test]
fn mimic_joints_follow_their_master() {
    let tree = KinematicTree::new(vec![
        LinkSpec::root("base"),
        LinkSpec::child("a", "base", hinge("ja")),
        LinkSpec::child("b", "a", mimic("jb", "ja")),
        LinkSpec::child("c", "b", mimic("jc", "jb")),
    ])
    .unwrap();
    assert_eq!(tree.variables().len(), 1);
    let mut poses = vec![Pose::identity(); 4];
    tree.fk_all(&[0.3], &Pose::identity(), &mut poses).unwrap();
    let angle = |i: usize| poses[i].rotation.angle();
    assert!((angle(1) - 0.3).abs() < 1e-14);
    // jb = 2·0.3 + 0.1 = 0.7 on top of 0.3; jc = 2·0.7 + 0.1 = 1.5 on top of 1.0.
    assert!((angle(2) - 1.0).abs() < 1e-14);
    assert!((angle(3) - 2.5).abs() < 1e-14);
}

fn err(links: Vec<LinkSpec>) -> IkError {
    KinematicTree::new(links).unwrap_err()
}

#[test]
fn malformed_trees_are_rejected() {
    let root = || LinkSpec::root("base");
    assert_eq!(
        err(vec![root(), root()]),
        IkError::DuplicateLink("base".into())
    );
    assert_eq!(
        err(vec![
            root(),
            LinkSpec::child("a", "base", hinge("j")),
            LinkSpec::child("b", "a", hinge("j"))
        ]),
        IkError::DuplicateJoint("j".into())
    );
    assert_eq!(
        err(vec![root(), LinkSpec::child("a", "nowhere", hinge("j"))]),
        IkError::UnknownParent {
            link: "a".into(),
            parent: "nowhere".into()
        }
    );
    assert!(matches!(
        err(vec![
            LinkSpec::child("a", "b", hinge("j1")),
            LinkSpec::child("b", "a", hinge("j2"))
        ]),
        IkError::NotATree { .. }
    ));
    assert!(matches!(
        err(vec![root(), LinkSpec::root("other")]),
        IkError::NotATree { .. }
    ));
    let cycle = err(vec![
        root(),
        LinkSpec::child("a", "b", hinge("j1")),
        LinkSpec::child("b", "a", hinge("j2")),
    ]);
    assert!(
        matches!(&cycle, IkError::NotATree { reason } if reason.contains("a, b")),
        "{cycle}"
    );
    assert!(matches!(err(vec![]), IkError::NotATree { .. }));
}

#[test]
fn bad_numbers_are_rejected() {
    let with = |j: JointSpec| {
        err(vec![
            LinkSpec::root("base"),
            LinkSpec::child("a", "base", j),
        ])
    };
    let mut j = hinge("j");
    j.origin.translation.x = f64::NAN;
    assert_eq!(
        with(j),
        IkError::NonFinite {
            what: "origin of joint j".into()
        }
    );
    let mut j = hinge("j");
    j.axis = Unit::new_unchecked(Vector3::new(f64::INFINITY, 0.0, 0.0));
    assert_eq!(
        with(j),
        IkError::NonFinite {
            what: "axis of joint j".into()
        }
    );
    let mut j = hinge("j");
    j.limits = Some(JointLimits {
        lower: 1.0,
        upper: -1.0,
    });
    assert_eq!(
        with(j),
        IkError::InvalidLimits {
            joint: "j".into(),
            lower: 1.0,
            upper: -1.0
        }
    );
    let mut j = hinge("j");
    j.limits = Some(JointLimits {
        lower: f64::NAN,
        upper: 1.0,
    });
    assert!(matches!(with(j), IkError::NonFinite { .. }));
    let mut j = mimic("j", "j");
    j.mimic.as_mut().unwrap().multiplier = f64::NAN;
    assert!(matches!(with(j), IkError::NonFinite { .. }));
}

#[test]
fn bad_mimic_masters_are_rejected() {
    let base = || LinkSpec::root("base");
    let e = err(vec![
        base(),
        LinkSpec::child("a", "base", mimic("j", "ghost")),
    ]);
    assert!(
        matches!(e, IkError::InvalidMimic { ref master, .. } if master == "ghost"),
        "{e}"
    );
    let e = err(vec![
        base(),
        LinkSpec::child("a", "base", JointSpec::fixed("f", Pose::identity())),
        LinkSpec::child("b", "a", mimic("j", "f")),
    ]);
    assert!(
        matches!(
            e,
            IkError::InvalidMimic {
                reason: "the master joint is fixed",
                ..
            }
        ),
        "{e}"
    );
    let e = err(vec![
        base(),
        LinkSpec::child("a", "base", mimic("j1", "j2")),
        LinkSpec::child("b", "a", mimic("j2", "j1")),
    ]);
    assert!(
        matches!(
            e,
            IkError::InvalidMimic {
                reason: "mimic joints follow each other in a cycle",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn bad_chain_requests_are_rejected() {
    let tree = KinematicTree::new(vec![
        LinkSpec::root("base"),
        LinkSpec::child("a", "base", hinge("ja")),
        LinkSpec::child("b", "base", hinge("jb")),
    ])
    .unwrap();
    assert_eq!(
        tree.chain("base", "ghost").unwrap_err(),
        IkError::UnknownLink("ghost".into())
    );
    assert_eq!(
        tree.chain("ghost", "a").unwrap_err(),
        IkError::UnknownLink("ghost".into())
    );
    assert_eq!(
        tree.chain("a", "b").unwrap_err(),
        IkError::NotAnAncestor {
            root: "a".into(),
            tip: "b".into()
        }
    );
    let mut out = vec![Pose::identity(); 2];
    assert!(matches!(
        tree.fk_all(&[0.0, 0.0], &Pose::identity(), &mut out),
        Err(IkError::DimensionMismatch { what: "out", .. })
    ));
    let mut out = vec![Pose::identity(); 3];
    assert!(matches!(
        tree.fk_all(&[0.0], &Pose::identity(), &mut out),
        Err(IkError::DimensionMismatch { what: "q", .. })
    ));
    assert!(matches!(
        tree.fk_all(&[0.0, f64::INFINITY], &Pose::identity(), &mut out),
        Err(IkError::NonFinite { .. })
    ));
    // Every error explains itself.
    assert_eq!(
        tree.chain("a", "b").unwrap_err().to_string(),
        "link `a` is not an ancestor of link `b`, so there is no chain between them"
    );
}

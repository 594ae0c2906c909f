use nalgebra::{Unit, Vector3};

/// The benchmark's seed configuration (the arm's park pose).
pub const PARK: [f64; 7] = [-1.7, 0.3, -1.5, -1.9, 0.0, -1.0, 0.0];

/// The chain's root link.
pub const ROOT: &str = "torso_lift_link";

/// The chain's tip frame.
pub const TIP: &str = "r_gripper_tool_frame";

fn movable(
    name: &str,
    kind: JointKind,
    xyz: [f64; 3],
    axis: [f64; 3],
    limits: Option<(f64, f64)>,
) -> JointSpec {
    JointSpec::movable(
        name,
        kind,
        Pose::translation(xyz[0], xyz[1], xyz[2]),
        Unit::new_normalize(Vector3::from(axis)),
        limits.map(|(lower, upper)| JointLimits { lower, upper }),
    )
}

fn fixed(name: &str, xyz: [f64; 3]) -> JointSpec {
    JointSpec::fixed(name, Pose::translation(xyz[0], xyz[1], xyz[2]))
}

/// The links of the right arm, `torso_lift_link` as root.
pub fn right_arm_links() -> Vec<LinkSpec> {
    use JointKind::{Continuous, Revolute};
    let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    vec![
        LinkSpec::root("torso_lift_link"),
        LinkSpec::child(
            "r_shoulder_pan_link",
            "torso_lift_link",
            movable("r_shoulder_pan_joint", Revolute, [0.0, -0.188, 0.0], z, Some((-2.2853981634, 0.714601836603))),
        ),
        LinkSpec::child(
            "r_shoulder_lift_link",
            "r_shoulder_pan_link",
            movable("r_shoulder_lift_joint", Revolute, [0.1, 0.0, 0.0], y, Some((-0.5236, 1.3963))),
        ),
        LinkSpec::child(
            "r_upper_arm_roll_link",
            "r_shoulder_lift_link",
            movable("r_upper_arm_roll_joint", Revolute, [0.0, 0.0, 0.0], x, Some((-3.9, 0.8))),
        ),
        LinkSpec::child("r_upper_arm_link", "r_upper_arm_roll_link", fixed("r_upper_arm_joint", [0.0, 0.0, 0.0])),
        LinkSpec::child(
            "r_elbow_flex_link",
            "r_upper_arm_link",
            movable("r_elbow_flex_joint", Revolute, [0.4, 0.0, 0.0], y, Some((-2.3213, 0.0))),
        ),
        LinkSpec::child(
            "r_forearm_roll_link",
            "r_elbow_flex_link",
            movable("r_forearm_roll_joint", Continuous, [0.0, 0.0, 0.0], x, None),
        ),
        LinkSpec::child("r_forearm_link", "r_forearm_roll_link", fixed("r_forearm_joint", [0.0, 0.0, 0.0])),
        LinkSpec::child(
            "r_wrist_flex_link",
            "r_forearm_link",
            movable("r_wrist_flex_joint", Revolute, [0.321, 0.0, 0.0], y, Some((-2.094, 0.0))),
        ),
        LinkSpec::child(
            "r_wrist_roll_link",
            "r_wrist_flex_link",
            movable("r_wrist_roll_joint", Continuous, [0.0, 0.0, 0.0], x, None),
        ),
        LinkSpec::child("r_gripper_palm_link", "r_wrist_roll_link", fixed("r_gripper_palm_joint", [0.0, 0.0, 0.0])),
        LinkSpec::child("r_gripper_tool_frame", "r_gripper_palm_link", fixed("r_gripper_tool_joint", [0.18, 0.0, 0.0])),
    ]
}

/// The right arm's tree.
pub fn right_arm_tree() -> KinematicTree {
    KinematicTree::new(right_arm_links()).expect("the PR2 right arm is a valid tree")
}

/// The benchmark chain, `torso_lift_link` → `r_gripper_tool_frame`.
pub fn right_arm() -> Chain {
    right_arm_tree().chain(ROOT, TIP).expect("the PR2 right arm chain exists")
}

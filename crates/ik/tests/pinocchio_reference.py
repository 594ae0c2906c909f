"""Reference FK and Jacobian of the PR2 right arm from Pinocchio.

Writes tests/data/pr2_right_arm_pinocchio.txt, read by tests/pr2_reference.rs.
Run with a Python that has `pin` and `example-robot-data` (e.g. /tmp/refvenv):

    python crates/ik/tests/pinocchio_reference.py [path/to/pr2.urdf]

Each data line holds, whitespace-separated: the 7 arm joint values (shoulder
pan, shoulder lift, upper arm roll, elbow flex, forearm roll, wrist flex,
wrist roll), the pose of r_gripper_tool_frame in torso_lift_link as a 3x4
matrix [R | t] row by row (12 numbers), and the 6x7 geometric Jacobian of
that frame (linear rows then angular, in the torso_lift_link frame, reference
point the tool frame) row by row (42 numbers). All other joints are at 0.
"""

import pathlib

import sys
import sysconfig

import numpy as np
import pinocchio as pin

ARM = [
    "r_shoulder_pan_joint",
    "r_shoulder_lift_joint",
    "r_upper_arm_roll_joint",
    "r_elbow_flex_joint",
    "r_forearm_roll_joint",
    "r_wrist_flex_joint",
    "r_wrist_roll_joint",
]
COUNT = 100
SEED = 20240602


def find_pr2_urdf() -> pathlib.Path:
    """The pr2.urdf of example-robot-data: the first argument, or the cmeel prefix."""
    if len(sys.argv) > 1:
        return pathlib.Path(sys.argv[1])
    share = pathlib.Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share"
    return share / "example-robot-data/robots/pr2_description/urdf/pr2.urdf"


def main() -> None:
    urdf = find_pr2_urdf()
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    root = model.getFrameId("torso_lift_link")
    tool = model.getFrameId("r_gripper_tool_frame")
    joints = [model.getJointId(n) for n in ARM]
    rng = np.random.default_rng(SEED)
    lines = []
    for _ in range(COUNT):
        q = pin.neutral(model)
        arm = []
        for jid in joints:
            j = model.joints[jid]
            if j.nq == 2:  # continuous joint: (cos, sin)
                a = rng.uniform(-np.pi, np.pi)
                q[j.idx_q : j.idx_q + 2] = [np.cos(a), np.sin(a)]
            else:
                lo = model.lowerPositionLimit[j.idx_q]
                hi = model.upperPositionLimit[j.idx_q]
                a = rng.uniform(lo, hi)
                q[j.idx_q] = a
            arm.append(a)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        o_root = data.oMf[root]
        root_tool = o_root.inverse() * data.oMf[tool]
        pin.computeJointJacobians(model, data, q)
        jac_world = pin.getFrameJacobian(model, data, tool, pin.LOCAL_WORLD_ALIGNED)
        r = o_root.rotation.T
        cols = [model.joints[jid].idx_v for jid in joints]
        jac = np.vstack([r @ jac_world[:3, cols], r @ jac_world[3:, cols]])
        pose = np.hstack([root_tool.rotation, root_tool.translation.reshape(3, 1)])
        numbers = list(arm) + list(pose.ravel()) + list(jac.ravel())
        lines.append(" ".join(repr(float(x)) for x in numbers))
    out = pathlib.Path(__file__).parent / "data" / "pr2_right_arm_pinocchio.txt"
    header = (
        "# PR2 right arm, torso_lift_link -> r_gripper_tool_frame, from Pinocchio "
        f"{pin.__version__} on example-robot-data's pr2.urdf; see tests/pinocchio_reference.py\n"
    )
    out.write_text(header + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()

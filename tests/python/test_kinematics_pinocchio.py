"""prospect's kinematics against Pinocchio on example-robot-data's real PR2
(issue 2's must-show): FK of every link on 1000 seeded configurations within
limits (<= 1e-9), the right arm's Jacobian (<= 1e-8), the assets' PR2 with
the same tool-frame poses as the real one, and IK round trips checked by
Pinocchio's FK."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import PR2_TOML
from refmodels import all_joint_values, pin_configuration, random_configuration, rotation_angle, urdf_joints

import prospect

N_CONFIGS = 1000
FK_TOLERANCE = 1e-9
JACOBIAN_TOLERANCE = 1e-8
RIGHT_ARM = ("torso_lift_link", "r_gripper_tool_frame")
SEED = 20240611


@pytest.fixture(scope="module")
def pin_pr2(pin: Any, real_pr2_urdf: Path) -> tuple[Any, Any]:
    # No mimic support requested: mimic joints are ordinary joints for
    # Pinocchio, and the test sets them from the URDF's mimic rules itself.
    model = pin.buildModelFromUrdf(str(real_pr2_urdf))
    return model, model.createData()


def configurations(robot: prospect.Robot, n: int, seed: int) -> list[dict[str, float]]:
    rng = np.random.default_rng(seed)
    limits = robot.variable_limits
    return [random_configuration(limits, rng) for _ in range(n)]


def test_same_links_and_variables(real_pr2: prospect.Robot, pin: Any, pin_pr2: tuple[Any, Any], real_pr2_urdf: Path) -> None:
    model, _ = pin_pr2
    joints = urdf_joints(real_pr2_urdf)
    movable = {n for n, j in joints.items() if j.kind != "fixed"}
    masters = {n for n in movable if joints[n].mimic is None}
    assert set(real_pr2.variable_names) == masters
    assert set(real_pr2.joint_names) == set(joints)
    pin_bodies = {f.name for f in model.frames if f.type == pin.FrameType.BODY}
    assert set(real_pr2.link_names) == pin_bodies
    assert len(real_pr2.link_names) == 82


def test_fk_of_every_link_matches_pinocchio(real_pr2: prospect.Robot, pin: Any, pin_pr2: tuple[Any, Any], real_pr2_urdf: Path) -> None:
    model, data = pin_pr2
    joints = urdf_joints(real_pr2_urdf)
    frame_ids = {name: model.getFrameId(name, pin.BODY) for name in real_pr2.link_names}
    worst = (0.0, "", -1)
    for k, q in enumerate(configurations(real_pr2, N_CONFIGS, SEED)):
        ours = real_pr2.fk(q)
        pin.framesForwardKinematics(model, data, pin_configuration(pin, model, all_joint_values(q, joints)))
        for name, fid in frame_ids.items():
            err = float(np.abs(ours[name] - data.oMf[fid].homogeneous).max())
            if err > worst[0]:
                worst = (err, name, k)
    print(f"\nFK: {N_CONFIGS} configurations x {len(frame_ids)} links, max |prospect - pinocchio| = {worst[0]:.3e} ({worst[1]}, configuration {worst[2]})")
    assert worst[0] <= FK_TOLERANCE


def test_right_arm_jacobian_matches_pinocchio(real_pr2: prospect.Robot, pin: Any, pin_pr2: tuple[Any, Any], real_pr2_urdf: Path) -> None:
    model, data = pin_pr2
    joints = urdf_joints(real_pr2_urdf)
    chain = real_pr2.chain(RIGHT_ARM)
    assert chain.dof == 7
    root, tip = model.getFrameId(RIGHT_ARM[0], pin.BODY), model.getFrameId(RIGHT_ARM[1], pin.BODY)
    cols = [model.idx_vs[model.getJointId(name)] for name in chain.joint_names]
    worst = 0.0
    for q in configurations(real_pr2, N_CONFIGS, SEED + 1):
        ours = real_pr2.jacobian(RIGHT_ARM, q)
        assert ours.shape == (6, 7)
        pq = pin_configuration(pin, model, all_joint_values(q, joints))
        pin.computeJointJacobians(model, data, pq)
        pin.updateFramePlacements(model, data)
        # LOCAL_WORLD_ALIGNED: the tip's velocity (linear, then angular) in
        # world axes; ours is in the chain root's axes, with the same
        # reference point (the tip), so one rotation converts.
        j_world = pin.getFrameJacobian(model, data, tip, pin.LOCAL_WORLD_ALIGNED)[:, cols]
        r = data.oMf[root].rotation
        theirs = np.vstack([r.T @ j_world[:3], r.T @ j_world[3:]])
        worst = max(worst, float(np.abs(ours - theirs).max()))
        # The chain object gives the same as the robot method.
        assert np.array_equal(chain.jacobian(q), ours)
    print(f"\nJacobian (right arm, {N_CONFIGS} configurations): max |prospect - pinocchio| = {worst:.3e}")
    assert worst <= JACOBIAN_TOLERANCE


def test_assets_pr2_has_the_real_tool_frames(real_pr2: prospect.Robot, pin: Any, pin_pr2: tuple[Any, Any], real_pr2_urdf: Path) -> None:
    ours = prospect.Robot.load(PR2_TOML)
    model, data = pin_pr2
    joints = urdf_joints(real_pr2_urdf)
    assert set(ours.variable_names) == set(real_pr2.variable_names)
    assert set(ours.link_names) == set(real_pr2.link_names)
    frames = ["r_gripper_tool_frame", "l_gripper_tool_frame", "wide_stereo_optical_frame"]
    ids = {f: model.getFrameId(f, pin.BODY) for f in frames}
    worst_real = worst_all = 0.0
    for q in configurations(ours, N_CONFIGS, SEED + 2):
        fk = ours.fk(q)
        pin.framesForwardKinematics(model, data, pin_configuration(pin, model, all_joint_values(q, joints)))
        for f, fid in ids.items():
            worst_real = max(worst_real, float(np.abs(fk[f] - data.oMf[fid].homogeneous).max()))
        fk_real = real_pr2.fk(q)
        worst_all = max(worst_all, max(float(np.abs(fk[n] - fk_real[n]).max()) for n in fk))
    print(f"\nassets PR2 vs real PR2: tool frames vs pinocchio {worst_real:.3e}, every link vs prospect on the real URDF {worst_all:.3e}")
    assert worst_real <= FK_TOLERANCE
    assert worst_all <= FK_TOLERANCE


def test_ik_round_trips_checked_by_pinocchio(real_pr2: prospect.Robot, pin: Any, pin_pr2: tuple[Any, Any], real_pr2_urdf: Path) -> None:
    model, data = pin_pr2
    joints = urdf_joints(real_pr2_urdf)
    chain = real_pr2.chain(RIGHT_ARM)
    park = prospect.Robot.load(PR2_TOML).arms["right"].park
    assert park is not None
    root, tip = model.getFrameId(RIGHT_ARM[0], pin.BODY), model.getFrameId(RIGHT_ARM[1], pin.BODY)
    rng = np.random.default_rng(SEED + 3)
    lo, hi = chain.lower, chain.upper
    lo = np.where(np.isfinite(lo), lo, -math.pi)
    hi = np.where(np.isfinite(hi), hi, math.pi)
    # Targets: the tool pose of random arm configurations, by Pinocchio.
    def tool_in_root(arm_q: np.ndarray) -> np.ndarray:
        values = dict(zip(chain.joint_names, map(float, arm_q)))
        pin.framesForwardKinematics(model, data, pin_configuration(pin, model, all_joint_values(values, joints)))
        return (data.oMf[root].inverse() * data.oMf[tip]).homogeneous

    targets = np.array([tool_in_root(rng.uniform(lo, hi)) for _ in range(N_CONFIGS)])
    q, ok = real_pr2.ik_batch(RIGHT_ARM, targets, q0=park)
    assert q.shape == (N_CONFIGS, 7) and ok.shape == (N_CONFIGS,) and ok.dtype == np.bool_
    pos_err, rot_err = [], []
    for k in np.flatnonzero(ok):
        assert np.all(q[k] >= chain.lower) and np.all(q[k] <= chain.upper)
        reached = tool_in_root(q[k])
        pos_err.append(float(np.linalg.norm(reached[:3, 3] - targets[k][:3, 3])))
        rot_err.append(rotation_angle(reached[:3, :3].T @ targets[k][:3, :3]))
    print(f"\nIK round trips: {ok.sum()}/{N_CONFIGS} solved; by Pinocchio's FK max position error {max(pos_err):.2e} m, max orientation error {max(rot_err):.2e} rad")
    assert ok.mean() >= 0.99
    assert max(pos_err) <= 1e-5 + 1e-9 and max(rot_err) <= 1e-5 + 1e-9

    # One call per target gives the same rows, and so does any number of threads.
    for k in range(10):
        if ok[k]:
            assert np.array_equal(real_pr2.ik(RIGHT_ARM, targets[k], q0=park).q, q[k])
        else:
            with pytest.raises(prospect.IkNotConverged):
                real_pr2.ik(RIGHT_ARM, targets[k], q0=park)
    q1, ok1 = real_pr2.ik_batch(RIGHT_ARM, targets[:200], q0=park, threads=1)
    q2, ok2 = real_pr2.ik_batch(RIGHT_ARM, targets[:200], q0=park, threads=2)
    assert np.array_equal(q1, q[:200]) and np.array_equal(q2, q[:200])
    assert np.array_equal(ok1, ok[:200]) and np.array_equal(ok2, ok[:200])

"""The Python API on the assets' PR2: loading, names, FK conventions,
chains, IK options and errors, the exception hierarchy, worlds and forks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import BOXES12, PR2_TOML, PR2_URDF

import prospect


@pytest.fixture(scope="module")
def pr2() -> prospect.Robot:
    return prospect.Robot.load(PR2_TOML)


def test_exception_hierarchy() -> None:
    for e in [prospect.ParseError, prospect.LoadError, prospect.SceneError, prospect.PlanningError, prospect.KinematicsError]:
        assert issubclass(e, prospect.ProspectError)
    assert issubclass(prospect.UrdfError, prospect.LoadError)
    assert issubclass(prospect.DescriptionError, prospect.LoadError)
    assert issubclass(prospect.IkError, prospect.KinematicsError)
    assert issubclass(prospect.IkNotConverged, prospect.IkError)
    assert prospect.ProspectError.__module__ == "prospect"


def test_names_and_arms(pr2: prospect.Robot) -> None:
    assert pr2.name == "pr2"
    assert pr2.link_names[0] == "base_footprint" and len(pr2.link_names) == 82
    assert len(pr2.joint_names) == 81 and len(pr2.variable_names) == 20
    assert pr2.variable_limits["torso_lift_joint"] == pytest.approx((0.0, 0.31), abs=0.01)
    assert pr2.variable_limits["r_forearm_roll_joint"] == (-math.inf, math.inf)
    assert set(pr2.arms) == {"left", "right"}
    right = pr2.arms["right"]
    assert (right.name, right.root, right.tip, right.dof) == ("right", "torso_lift_link", "r_gripper_tool_frame", 7)
    assert right.park is not None and right.park.shape == (7,)
    assert pr2.default_configuration["torso_lift_joint"] == pytest.approx(0.15)


def test_fk_conventions(pr2: prospect.Robot) -> None:
    zero = pr2.fk()
    assert set(zero) == set(pr2.link_names)
    assert zero["base_footprint"].shape == (4, 4)
    assert np.array_equal(zero["base_footprint"], np.eye(4))
    # Joints not given stay at 0; arrays in variable order give the same.
    assert all(np.array_equal(zero[n], a) for n, a in pr2.fk({}).items())
    assert all(np.array_equal(zero[n], a) for n, a in pr2.fk(np.zeros(len(pr2.variable_names))).items())
    up = pr2.fk({"torso_lift_joint": 0.2})
    assert up["torso_lift_link"][2, 3] - zero["torso_lift_link"][2, 3] == pytest.approx(0.2)
    # Mimic joints follow their master: both fingers open together.
    closed, opened = pr2.fk({"r_gripper_l_finger_joint": 0.0}), pr2.fk({"r_gripper_l_finger_joint": 0.5})
    for link in ["r_gripper_l_finger_tip_link", "r_gripper_r_finger_tip_link"]:
        assert not np.allclose(closed[link], opened[link])


def test_fk_into_writes_the_poses_of_fk(pr2: prospect.Robot) -> None:
    q = {"torso_lift_joint": 0.2, "r_elbow_flex_joint": -1.0, "r_gripper_l_finger_joint": 0.3}
    poses = pr2.fk(q)
    out = np.full((len(pr2.link_names), 4, 4), np.nan)
    assert pr2.fk_into(q, out) is None
    for k, name in enumerate(pr2.link_names):
        assert np.array_equal(out[k], poses[name]), name
    values = np.zeros(len(pr2.variable_names))
    pr2.fk_into(values, out)
    assert np.array_equal(out[0], pr2.fk()[pr2.link_names[0]])
    # A strided view (not C-contiguous) is written element by element.
    wide = np.full((len(pr2.link_names), 4, 8), np.nan)
    pr2.fk_into(q, wide[:, :, ::2])
    for k, name in enumerate(pr2.link_names):
        assert np.array_equal(wide[k, :, ::2], poses[name]), name
    with pytest.raises(prospect.KinematicsError, match=r"fk_into needs \(\d+, 4, 4\)"):
        pr2.fk_into(q, np.zeros((3, 4, 4)))
    with pytest.raises(TypeError):
        pr2.fk_into(q, np.zeros((len(pr2.link_names), 4, 4), dtype=np.float32))


def test_unknown_and_mimic_joints_are_clear_errors(pr2: prospect.Robot) -> None:
    with pytest.raises(prospect.KinematicsError, match='unknown joint "r_elbow"'):
        pr2.fk({"r_elbow": 0.1})
    with pytest.raises(prospect.KinematicsError, match="mimic joint .*r_gripper_l_finger_joint"):
        pr2.fk({"r_gripper_r_finger_joint": 0.1})
    with pytest.raises(prospect.KinematicsError, match="fixed"):
        pr2.fk({"r_gripper_palm_joint": 0.1})
    with pytest.raises(prospect.KinematicsError, match="20 joint variables"):
        pr2.fk([0.0, 1.0])
    with pytest.raises(prospect.KinematicsError, match="not finite"):
        pr2.fk({"torso_lift_joint": math.nan})


def test_chain_specs(pr2: prospect.Robot) -> None:
    right = pr2.chain("right")
    pair = pr2.chain(("torso_lift_link", "r_gripper_tool_frame"))
    assert pair.name is None and pair.joint_names == right.joint_names
    q = right.park
    assert np.array_equal(right.fk(q), pair.fk(q))
    assert np.array_equal(pr2.jacobian("right", q), pr2.jacobian(right, q))
    assert np.array_equal(right.fk_batch(np.array([q, q]))[1], right.fk(q))
    # A dict takes robot joint names; others of the robot are ignored.
    as_dict = dict(zip(right.joint_names, q))
    as_dict["torso_lift_joint"] = 0.3
    assert np.array_equal(right.fk(as_dict), right.fk(q))
    with pytest.raises(prospect.KinematicsError, match='no arm "middle"'):
        pr2.chain("middle")
    with pytest.raises(prospect.KinematicsError, match="unknown link"):
        pr2.chain(("torso_lift_link", "nowhere"))
    with pytest.raises(TypeError):
        pr2.chain(3)


def test_ik(pr2: prospect.Robot) -> None:
    right = pr2.chain("right")
    target = right.fk(right.park + 0.3)
    sol = pr2.ik("right", target)
    assert sol.position_error <= 1e-5 and sol.orientation_error <= 1e-5
    assert np.allclose(right.fk(sol.q)[:3, 3], target[:3, 3], atol=1e-5)
    loose = pr2.ik("right", target, q0=right.park, position_tolerance=1e-3, orientation_tolerance=1e-3, seed=3)
    assert loose.iterations <= sol.iterations
    with pytest.raises(TypeError, match="unknown IK option"):
        pr2.ik("right", target, tolerance=1e-3)
    with pytest.raises(prospect.IkError, match="max_iterations"):
        pr2.ik("right", target, max_iterations=0)
    far = target.copy()
    far[:3, 3] += 5.0
    with pytest.raises(prospect.IkNotConverged) as e:
        pr2.ik("right", far, max_restarts=2)
    assert e.value.best_q.shape == (7,) and e.value.position_error > 3.0 and e.value.restarts == 2
    bad = target.copy()
    bad[:3, :3] *= 2.0
    with pytest.raises(prospect.KinematicsError, match="not a rotation"):
        pr2.ik("right", bad)
    q, ok = pr2.ik_batch("right", np.array([target, far]), max_restarts=2)
    assert ok.tolist() == [True, False] and q.shape == (2, 7)
    q2, _ = pr2.ik_batch("right", np.array([target, far]), q0=np.array([right.park, right.park]), max_restarts=2, threads=2)
    assert np.array_equal(q, q2)
    with pytest.raises(ValueError):
        pr2.ik_batch("right", np.array([target]), threads=0)


def test_load_errors(tmp_path) -> None:  # type: ignore[no-untyped-def]
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'>")
    with pytest.raises(prospect.UrdfError, match="bad.urdf"):
        prospect.Robot.from_urdf(bad)
    with pytest.raises(prospect.LoadError, match="missing.urdf"):
        prospect.Robot.from_urdf(tmp_path / "missing.urdf")
    desc = tmp_path / "d.toml"
    desc.write_text(f'name = "x"\nurdf = "{PR2_URDF}"\n[torso]\njoint = "no_joint"\n')
    with pytest.raises(prospect.DescriptionError, match="no_joint"):
        prospect.Robot.load(desc)


def test_world_state_and_forks(pr2: prospect.Robot) -> None:
    world = prospect.World(pr2, BOXES12)
    assert "counter_east" in world.environment_links
    assert world.joint("torso_lift_joint") == pytest.approx(0.15)
    assert not world.in_collision()
    fork = world.fork()
    fork.set_base(1.1, 0.0, 0.0)
    fork.set_joints({"torso_lift_joint": 0.3})
    assert fork.in_collision()
    assert any(b == ("environment", "counter_east") for _, b in fork.collisions())
    assert world.base == (0.0, 0.0, 0.0) and world.joint("torso_lift_joint") == pytest.approx(0.15)
    assert np.allclose(fork.link_pose("base_footprint")[:3, 3], [1.1, 0.0, 0.0])
    with pytest.raises(prospect.KinematicsError):
        fork.set_base(math.nan, 0.0)
    empty = prospect.World(pr2)
    assert empty.collisions(self_collision=False) == []

"""The MuJoCo reality (prospect.mujoco): physics sanity, bad input, and one
run each way of a one-object scene. Skips when mujoco is not importable, unless
PROSPECT_REQUIRE_REFERENCES=1, where that fails."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import prospect
from conftest import ASSETS, REPO, missing

try:
    import mujoco  # noqa: F401

    HAVE_MUJOCO = True
except ImportError:
    HAVE_MUJOCO = False


@pytest.fixture(autouse=True)
def _need_mujoco() -> None:
    if not HAVE_MUJOCO:
        missing("mujoco (pip install 'prospect[mujoco]')")


def _cup_scene(d: Path, extra: str = "") -> Path:
    """The kitchen, the PR2 and only the cup on the sink counter."""
    text = f"""name = "cup-only"
environment = "{ASSETS / 'kitchen' / 'kitchen.urdf'}"
surfaces = ["sink_area_surface", "kitchen_island_surface", "dining_table_surface"]
[robot]
description = "{ASSETS / 'robots' / 'pr2' / 'pr2.toml'}"
base = [0.3, 0.5, 0.0]
[[objects]]
name = "cup"
type = "cup"
model = "{ASSETS / 'objects' / 'cup.urdf'}"
pose = {{ xyz = [1.45, 0.30, 0.895], rpy = [0, 0, 0] }}
grasps = ["front", "back", "left", "right", "top"]
{extra}
[[transport]]
object = "cup"
search_surface = "sink_area_surface"
target = {{ surface = "dining_table_surface", xyz = [-0.82, -0.80, 0.785], rpy = [0, 0, 0] }}
"""
    p = d / "cup.toml"
    p.write_text(text)
    return p


def _top(x: float, y: float, z: float) -> np.ndarray:
    """A tool pose pointing down at (x, y, z), fingers closing along world x."""
    t = np.eye(4)
    t[:3, :3] = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]
    t[:3, 3] = [x, y, z]
    return t


def _reality(tmp_path: Path) -> Any:
    from prospect.mujoco import MujocoReality, convert

    path = _cup_scene(tmp_path)
    return MujocoReality(prospect.Scene.load(path), convert(path), seed=1)


def _grasp_cup(r: Any) -> np.ndarray:
    """Drives to the counter and grasps the cup from above; its pose then."""
    r.navigate(0.80, 0.30, 0.0)
    r.move_torso(0.30)
    cup = r.object_pose("cup")[:3, 3].copy()
    r.set_gripper("right", 0.09)
    r.move_arm("right", np.stack([_top(cup[0], cup[1], cup[2] + 0.2), _top(cup[0], cup[1], cup[2] + 0.02)]), "cup")
    r.grip("right", "cup", 30.0)
    assert "right" in r.held
    return cup


def _in_palm(r: Any) -> np.ndarray:
    palm = r.palm["right"]
    p = np.eye(4)
    p[:3, :3] = r.d.xmat[palm].reshape(3, 3)
    p[:3, 3] = r.d.xpos[palm]
    return np.linalg.inv(p) @ r.object_pose("cup")


def test_a_held_object_slips_less_than_a_centimetre_over_a_five_second_carry(tmp_path: Path) -> None:
    r = _reality(tmp_path)
    cup = _grasp_cup(r)
    r.move_arm("right", _top(cup[0], cup[1], cup[2] + 0.15)[None], None)
    before, t0 = _in_palm(r), float(r.d.time)
    r.navigate(0.45, 0.00, 0.6)
    tool = r._id(mujoco.mjtObj.mjOBJ_BODY, "r_gripper_tool_frame")
    up = _top(*(r.d.xpos[tool] + [0.0, 0.0, 0.06]))
    r.move_arm("right", up[None], None)
    r.navigate(0.80, 0.30, 0.0)
    carried = float(r.d.time) - t0
    assert carried >= 5.0, carried
    slip = float(np.linalg.norm(_in_palm(r)[:3, 3] - before[:3, 3]))
    assert slip < 0.01, f"the cup slipped {slip * 100:.2f} cm in the hand over {carried:.1f} s"


def test_a_placed_object_rests_within_a_centimetre_of_where_it_was_released(tmp_path: Path) -> None:
    r = _reality(tmp_path)
    cup = _grasp_cup(r)
    r.move_arm("right", _top(cup[0], cup[1], cup[2] + 0.12)[None], None)
    # Put it down 6 cm to the left, just above the counter.
    r.move_arm("right", _top(cup[0], cup[1] + 0.06, cup[2] + 0.023)[None], None)
    released = r.object_pose("cup")[:3, 3].copy()
    r.release("right")
    # The retreat names the object it leaves, as the plans' retreat does.
    r.move_arm("right", _top(cup[0], cup[1] + 0.06, cup[2] + 0.2)[None], "cup")
    r.delivered([], settle_s=2.0)
    rest = r.object_pose("cup")
    moved = float(np.linalg.norm(rest[:3, 3] - released))
    assert moved < 0.01, f"the cup came to rest {moved * 100:.2f} cm from where it was released"
    assert rest[2, 2] > math.cos(math.radians(5)), "the cup tipped over"
    assert not r.held


def test_an_object_dropped_from_ten_centimetres_lands_on_the_counter_and_stays(tmp_path: Path) -> None:
    r = _reality(tmp_path)
    rest = r.object_pose("cup")
    adr = r.jq["cup:free"]
    r.d.qpos[adr + 2] += 0.10
    r.d.qvel[r.jv["cup:free"] : r.jv["cup:free"] + 6] = 0.0
    r.delivered([], settle_s=1.5)
    landed = r.object_pose("cup")
    r.delivered([], settle_s=2.0)
    later = r.object_pose("cup")
    assert abs(landed[2, 3] - rest[2, 3]) < 0.005, f"the cup is at z {landed[2, 3]:.3f}, resting was {rest[2, 3]:.3f}"
    assert float(np.linalg.norm(landed[:2, 3] - rest[:2, 3])) < 0.01
    assert float(np.linalg.norm(later[:3, 3] - landed[:3, 3])) < 0.002, "the cup does not stay where it landed"
    assert landed[2, 2] > math.cos(math.radians(5)), "the cup tipped over"


def test_an_arm_that_presses_on_an_object_stops_before_it_tips_it(tmp_path: Path) -> None:
    r = _reality(tmp_path)
    r.navigate(0.80, 0.30, 0.0)
    r.move_torso(0.30)
    cup = r.object_pose("cup")[:3, 3].copy()
    r.set_gripper("right", 0.09)
    # A finger (4.5 cm from the tool frame along x) comes down on the cup's rim.
    down = np.stack([_top(cup[0] + 0.045, cup[1], cup[2] + 0.2), _top(cup[0] + 0.045, cup[1], cup[2] - 0.02)])
    with pytest.raises(prospect.PlanFailure) as e:
        r.move_arm("right", down, None)
    assert e.value.args[0] == "manipulation-goal-in-collision"
    assert "touched the cup" in e.value.args[1]
    after = r.object_pose("cup")
    assert float(np.linalg.norm(after[:3, 3] - cup)) < 0.01, "the arm pushed the cup"
    assert after[2, 2] > math.cos(math.radians(5)), "the arm tipped the cup"


def test_a_path_through_the_counter_is_not_clear_and_one_above_it_is(tmp_path: Path) -> None:
    r = _reality(tmp_path)
    r.navigate(0.80, 0.30, 0.0)
    r.move_torso(0.30)
    q = np.array([r._q(j) for j in r.c.robot.arms["right"]["joints"]])
    cur = dict(zip(r.c.robot.arms["right"]["joints"], q))
    x, y = 1.35, 0.0  # on the sink counter, away from the cup
    high = r._solve("right", _top(x, y, 1.05), q)
    inside = r._solve("right", _top(x, y, 0.80), q)
    assert high is not None and inside is not None
    assert not r._blocked(high)
    assert r._blocked(inside), "the fingers 5 cm inside the counter are not blocked"
    assert r._path_clear(cur, [high])
    assert not r._path_clear(cur, [high, inside])


def test_a_motion_already_at_its_goal_takes_no_time(tmp_path: Path) -> None:
    r = _reality(tmp_path)
    assert r.move_torso(0.25) > 0.0
    t = float(r.d.time)
    assert r.move_torso(0.25) == 0.0
    assert float(r.d.time) == t


def test_fingers_closing_on_nothing_are_gripper_closed_completely(tmp_path: Path) -> None:
    r = _reality(tmp_path)
    r.set_gripper("right", 0.09)
    with pytest.raises(prospect.PlanFailure) as e:
        r.grip("right", "cup", 30.0)
    assert e.value.args[0] == "gripper-closed-completely"
    assert r.raised == {"gripper-closed-completely": 1}


def test_a_mesh_mujoco_cannot_read_names_the_file_and_the_element(tmp_path: Path) -> None:
    from prospect.mujoco import ConversionError, convert

    bad = tmp_path / "broken.stl"
    bad.write_bytes(b"not a mesh at all")
    obj = tmp_path / "thing.urdf"
    obj.write_text(
        '<robot name="thing"><link name="thing"><inertial><mass value="0.1"/>'
        '<inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>'
        f'<collision><geometry><mesh filename="{bad}"/></geometry></collision></link></robot>'
    )
    extra = f"""[[objects]]
name = "thing"
type = "thing"
model = "{obj}"
pose = {{ xyz = [1.45, 0.6, 0.9], rpy = [0, 0, 0] }}
grasps = ["top"]
"""
    with pytest.raises(ConversionError) as e:
        convert(_cup_scene(tmp_path, extra))
    assert e.value.file == str(bad)
    assert 'mesh filename="' in e.value.element and "link name=\"thing\"" in e.value.element
    missing_mesh = tmp_path / "missing.urdf"
    missing_mesh.write_text(obj.read_text().replace(str(bad), "nowhere.stl"))
    with pytest.raises(ConversionError, match=r"missing\.urdf: .*nowhere\.stl.*does not exist"):
        convert(_cup_scene(tmp_path, extra.replace(str(obj), str(missing_mesh))))


def test_a_robot_without_actuable_joints_is_a_conversion_error(tmp_path: Path) -> None:
    from prospect.mujoco import ConversionError, convert

    desc = tmp_path / "pr2.toml"
    text = (ASSETS / "robots" / "pr2" / "pr2.toml").read_text()
    desc.write_text(text.replace('urdf = "pr2.urdf"', f'urdf = "{ASSETS / "robots" / "pr2" / "pr2.urdf"}"').replace(
        'joint = "torso_lift_joint"', 'joint = "base_footprint_joint"'))
    scene = _cup_scene(tmp_path).read_text().replace(str(ASSETS / "robots" / "pr2" / "pr2.toml"), str(desc))
    (tmp_path / "cup.toml").write_text(scene)
    with pytest.raises(ConversionError) as e:
        convert(tmp_path / "cup.toml")
    assert e.value.file == str(desc) and "base_footprint_joint" in e.value.element


def test_an_experiment_in_physics_has_the_experiment_keys(tmp_path: Path) -> None:
    # One object, once each way: the full breakfast takes minutes in physics
    # (benchmarks/mujoco_experiment.py runs it).
    report = prospect.experiment(prospect.Scene.load(str(_cup_scene(tmp_path))), runs=1, reality="mujoco")
    d = report.to_dict()
    assert sorted(d) == ["cost", "rollouts", "runs", "seed", "wall_s", "with_projection", "without_projection"]
    for s in (report.without_projection, report.with_projection):
        assert s.success_rate.n == 1 and s.failures_per_run.n == 1
    assert report.with_projection.fidelity is not None and report.without_projection.fidelity is None
    assert report.first_with.projection and not report.first_without.projection


def test_the_command_line_prints_the_experiment_keys_both_ways(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "prospect.mujoco", "experiment", "--scene", str(_cup_scene(tmp_path)), "--runs", "1", "--json"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    keys = {"cost", "rollouts", "runs", "seed", "wall_s", "with_projection", "without_projection"}
    assert keys <= set(report)
    for way in ("without_projection", "with_projection"):
        s = report[way]
        assert s["success_rate"]["n"] == 1 and s["failures_per_run"]["n"] == 1
        assert isinstance(s["physics_failures"], dict) and s["wall_s_per_run"] > 0
    assert report["with_projection"]["fidelity"]["transports"] == 1


def test_an_unknown_reality_is_a_value_error() -> None:
    with pytest.raises(ValueError, match="reality"):
        prospect.experiment(runs=1, reality="bullet")


def test_bad_input_on_the_command_line_is_exit_code_2(tmp_path: Path) -> None:
    def run(*args: str) -> Any:
        return subprocess.run(
            [sys.executable, "-m", "prospect.mujoco", "experiment", *args], capture_output=True, text=True, cwd=REPO, timeout=60
        )

    out = run("--runs", "0")
    assert out.returncode == 2 and "--runs" in out.stderr
    out = run("--scene", str(tmp_path / "nowhere.toml"))
    assert out.returncode == 2 and "nowhere.toml" in out.stderr

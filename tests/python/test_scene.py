"""Scenes from Python: the built-in breakfast scene, scene files, and the
errors of bad ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import ASSETS

import prospect

BREAKFAST = ASSETS / "scenes" / "breakfast.toml"


def test_breakfast_scene() -> None:
    scene = prospect.Scene.breakfast()
    assert scene.name == "breakfast" and scene.file.name == "breakfast.toml" and scene.file.is_file()
    names = [o["name"] for o in scene.objects]
    assert names == [t["object"] for t in scene.transports] and "milk" in names
    milk = scene.objects[names.index("milk")]
    assert milk["type"] == "milk" and milk["pose"].shape == (4, 4) and milk["grasps"]
    t = scene.transports[names.index("milk")]
    assert t["target_surface"] in scene.surfaces and t["target"].shape == (4, 4)
    assert scene.robot.name == "pr2" and set(scene.robot.arms) == {"left", "right"}
    world = scene.world()
    assert not world.in_collision()
    world.set_base(1.5, 0.0)
    assert scene.world().base != world.base  # a fork


def test_load_a_scene_file() -> None:
    scene = prospect.Scene.load(BREAKFAST)
    assert [o["name"] for o in scene.objects] == [o["name"] for o in prospect.Scene.breakfast().objects]
    assert np.array_equal(scene.objects[0]["pose"], prospect.Scene.breakfast().objects[0]["pose"])


def test_bad_scene_files(tmp_path: Path) -> None:
    with pytest.raises(prospect.LoadError, match="missing.toml"):
        prospect.Scene.load(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = \n")
    with pytest.raises(prospect.SceneError, match="bad.toml"):
        prospect.Scene.load(bad)
    text = BREAKFAST.read_text()
    moved = tmp_path / "moved.toml"
    # Paths are relative to the scene file: point them back at the assets.
    moved.write_text(text.replace('"../', f'"{ASSETS}/'))
    assert prospect.Scene.load(moved).name == "breakfast"
    unknown = tmp_path / "unknown.toml"
    unknown.write_text(text.replace('"../', f'"{ASSETS}/').replace('search_surface = "', 'search_surface = "nowhere_', 1))
    with pytest.raises(prospect.SceneError, match="nowhere_"):
        prospect.Scene.load(unknown)


def test_scene_world_objects() -> None:
    scene = prospect.Scene.breakfast()
    world = scene.world()
    assert world.object_names == [o["name"] for o in scene.objects]
    milk = next(o for o in scene.objects if o["name"] == "milk")
    assert np.array_equal(world.object_pose("milk"), milk["pose"])
    moved = milk["pose"].copy()
    moved[0, 3] += 0.1
    world.set_object_pose("milk", moved)
    assert np.allclose(world.object_pose("milk"), moved)
    assert np.array_equal(scene.world().object_pose("milk"), milk["pose"])
    with pytest.raises(prospect.SceneError, match="teapot"):
        world.object_pose("teapot")

"""prospect.ProjectionSettings: the projection options of run, project,
experiment and sweep in one dataclass, with the names and defaults of the
Rust struct, checked when made; each field reaches Rust as the CLI's flag
of the same meaning does."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace
from typing import Any

import pytest
from test_cli_json import cli_json, without_wall

import prospect
from prospect import _native
from prospect import sweeps as sw
from prospect.settings import COST_NAMES, ProjectionSettings


def test_the_defaults_are_rusts() -> None:
    rust = _native.projection_defaults()
    assert dataclasses.asdict(ProjectionSettings()) == rust
    assert sorted(rust) == sorted(f.name for f in dataclasses.fields(ProjectionSettings))
    assert COST_NAMES == ("distance", "failures")


@pytest.mark.parametrize(
    "field, value, error, message",
    [
        ("rollouts", 0, ValueError, "rollouts must be at least 1, got 0"),
        ("rollouts", -3, ValueError, "rollouts must be at least 1"),
        ("rollouts", 2.5, TypeError, "rollouts must be an int"),
        ("rollouts", True, TypeError, "rollouts must be an int"),
        ("max_rollouts", 0, ValueError, "max_rollouts must be at least 1"),
        ("threads", 0, ValueError, "threads must be at least 1"),
        ("threads", "2", TypeError, "threads must be an int >= 1 or None"),
        ("cost", "cheapest", ValueError, 'cost must be one of "distance", "failures" or a callable'),
        ("cost", 3, TypeError, "cost must be"),
        ("reproject", -0.1, ValueError, "reproject must be"),
        ("reproject", math.nan, ValueError, "reproject must be"),
        ("reproject", (0.02, math.inf), ValueError, "reproject must be"),
        ("reproject", (0.02, 0.5, 1.0), TypeError, "reproject must be"),
        ("pose_margin_m", math.nan, ValueError, "pose_margin_m must be a finite distance"),
        ("pose_margin_m", -0.01, ValueError, "pose_margin_m must be a finite distance"),
        ("pose_margin_m", math.inf, ValueError, "pose_margin_m must be a finite distance"),
        ("deadline", -1.0, ValueError, "deadline must be a time budget from 0 to 86400 seconds"),
        ("deadline", math.nan, ValueError, "deadline must be a time budget"),
        ("deadline", 86_401.0, ValueError, "deadline must be a time budget"),
    ],
)
def test_a_bad_value_is_refused_when_made(field: str, value: Any, error: type, message: str) -> None:
    with pytest.raises(error, match=f"ProjectionSettings.{message}"):
        ProjectionSettings(**{field: value})
    # A changed copy is checked again.
    with pytest.raises(error, match=f"ProjectionSettings.{message}"):
        dataclasses.replace(ProjectionSettings(), **{field: value})


def test_values_are_normalised_and_frozen() -> None:
    s = ProjectionSettings(reproject=0.02, pose_margin_m=0, deadline=1)
    assert s.reproject == (0.02, 0.5) and s.pose_margin_m == 0.0 and isinstance(s.pose_margin_m, float)
    assert s.deadline == 1.0 and isinstance(s.deadline, float)
    assert ProjectionSettings(reproject=[0.1, 0.2]).reproject == (0.1, 0.2)  # type: ignore[arg-type]
    assert ProjectionSettings(rollouts=2, max_rollouts=1).max_rollouts == 1  # one batch of 2, as in Rust
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.rollouts = 8  # type: ignore[misc]

    def mine(rollout: prospect.Rollout, base: Any) -> float:
        return 0.0

    assert ProjectionSettings(cost=mine).cost_name == "mine" and ProjectionSettings().cost_name == "distance"


def test_the_functions_take_only_settings() -> None:
    with pytest.raises(TypeError, match="projection must be a prospect.ProjectionSettings"):
        prospect.project(object="milk", projection={"rollouts": 4})  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="rollouts"):
        prospect.run(seed=1, rollouts=4)  # type: ignore[call-arg]
    with pytest.raises(TypeError, match="project"):
        prospect.run(seed=1, project=True)  # type: ignore[call-arg]


def test_the_native_layer_checks_what_it_is_handed() -> None:
    # The package checks first; the native functions check again whatever they are handed.
    fields = dataclasses.asdict(ProjectionSettings())
    scene = prospect.Scene.breakfast()
    for field, value, message in [
        ("deadline", -1.0, "deadline must be a time budget"),
        ("deadline", math.nan, "deadline must be a time budget"),
        ("pose_margin_m", math.inf, "pose_margin_m"),
        ("rollouts", 0, "rollouts must be at least 1"),
        ("threads", 0, "threads must be at least 1"),
        ("cost", "cheapest", "cost must be"),
    ]:
        with pytest.raises(ValueError, match=message):
            _native.project(scene, "milk", projection=SimpleNamespace(**{**fields, field: value}))
    with pytest.raises(AttributeError, match="max_rollouts"):
        _native.project(scene, "milk", projection=SimpleNamespace(rollouts=4))


def test_run_settings_reach_rust_as_the_cli_flags() -> None:
    expected = cli_json(
        "run", "--seed", "5", "--projection", "--rollouts", "2", "--max-rollouts", "6", "--cost", "failures",
        "--reproject", "0.03", "--pose-margin", "0.02", "--projection-threads", "1",
    )  # fmt: skip
    settings = ProjectionSettings(rollouts=2, max_rollouts=6, cost="failures", reproject=0.03, pose_margin_m=0.02, threads=1)
    got = prospect.run(seed=5, projection=settings).to_dict()
    assert without_wall(got) == without_wall(expected)
    assert got != without_wall(prospect.run(seed=5, projection=ProjectionSettings()).to_dict())


def test_project_settings_reach_rust_as_the_cli_flags() -> None:
    expected = cli_json("project", "--object", "bowl", "--seed", "6", "--rollouts", "3", "--max-rollouts", "3", "--pose-margin", "0")
    got = prospect.project(object="bowl", seed=6, projection=ProjectionSettings(rollouts=3, max_rollouts=3, pose_margin_m=0.0)).to_dict()
    assert without_wall(got) == without_wall(expected)
    assert len(got["rollouts"]) == 3


def test_experiment_settings_reach_rust_as_the_cli_flags() -> None:
    # A reproject threshold is the third way of `--with-reprojection`; the runs with projection keep the paper's policy.
    expected = cli_json("experiment", "--runs", "2", "--seed", "4", "--rollouts", "2", "--cost", "failures", "--with-reprojection", "--reproject", "0.03")
    settings = ProjectionSettings(rollouts=2, cost="failures", reproject=0.03)
    got = prospect.experiment(runs=2, seed=4, projection=settings, run_threads=2).to_dict()
    assert "with_reprojection" in got and got["rollouts"] == 2 and got["cost"] == "failures"
    assert without_wall(got) == without_wall(expected)


def test_a_sweep_configuration_holds_settings() -> None:
    fewest = ProjectionSettings(cost="failures", reproject=(0.03, 0.4))
    g = sw.grid(projection=[ProjectionSettings(), fewest], rollouts=[1, 2], runs=3)
    assert len(g) == 4 and {(c.projection.cost, c.projection.rollouts) for c in g} == {(n, r) for n in COST_NAMES for r in (1, 2)}
    c = g[-1]
    assert c.projection == dataclasses.replace(fewest, rollouts=2)
    assert sw.Configuration.of(c.to_dict()) == c and sw.Configuration.of(c.to_dict()).key == c.key
    assert c.to_dict()["reproject"] == [0.03, 0.4] and sorted(c.to_dict()) == sorted(sw.DEFAULTS)
    # A (metres, radians) pair is one value of a grid, not an axis.
    assert [x.projection.reproject for x in sw.grid(reproject=(0.03, 0.4))] == [(0.03, 0.4)]
    with pytest.raises(ValueError, match="a sweep's cost must be a name"):
        sw.Configuration(projection=ProjectionSettings(cost=lambda r, b: 0.0))
    with pytest.raises(ValueError, match="ProjectionSettings.rollouts"):
        sw.grid(rollouts=[0])

"""A suite from Python (issue 24): `prospect.suite` is `prospect suite
--json`, and a sweep whose scene axis is the suite's files, pooled with
`SweepReport.suite()`, gives the same figures as `prospect suite` (the same
Rust statistics on the same samples in the same order). Runs the CLI of the
same build (see test_cli_json); without one those tests skip."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any, Dict

import pytest
from conftest import REPO
from test_cli_json import cli, without_wall

import prospect
from prospect import sweeps as sw

SCENES = [REPO / "assets" / "scenes" / "breakfast.toml", REPO / "tests" / "scenes" / "undeliverable_first.toml"]
RUNS, SEED, ROLLOUTS = 3, 5, 2
SETTINGS = prospect.ProjectionSettings(rollouts=ROLLOUTS)


@pytest.fixture(scope="module")
def cli_suite() -> Dict[str, Any]:
    exe = cli()
    if exe is None:
        pytest.skip("no prospect binary (cargo build -p prospect-cli)")
    args = [str(exe), "suite", *map(str, SCENES), "--runs", str(RUNS), "--seed", str(SEED), "--rollouts", str(ROLLOUTS), "--json"]
    out = subprocess.run(args, capture_output=True, text=True, check=True)
    report: Dict[str, Any] = json.loads(out.stdout)
    return report


def close(a: Any, b: Any, path: str = "") -> None:
    """`a` equals `b`, numbers to 1e-9."""
    if isinstance(a, dict) and isinstance(b, dict):
        assert set(a) == set(b), f"{path}: {sorted(a)} != {sorted(b)}"
        for k in a:
            close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list) and isinstance(b, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert a == pytest.approx(b, abs=1e-9), f"{path}: {a} != {b}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def test_prospect_suite_is_the_cli(cli_suite: Dict[str, Any]) -> None:
    report = prospect.suite(SCENES, runs=RUNS, seed=SEED, projection=SETTINGS, run_threads=2)
    assert isinstance(report, prospect.SuiteReport)
    assert [r.name for r in report.scenes] == ["breakfast", "undeliverable-first"]
    close(without_wall(report.to_dict()), without_wall(cli_suite))
    # Every key of the CLI's JSON, wall times included, and a table to print.
    assert set(report.to_dict()["pooled"]) == set(cli_suite["pooled"])
    assert "pooled" in repr(report) and "undeliverable-first" in repr(report)


def test_a_sweep_over_the_suite_pools_as_the_cli(cli_suite: Dict[str, Any], tmp_path: Path) -> None:
    pytest.importorskip("pyarrow")
    configs = sw.grid(scene=[str(s) for s in SCENES], runs=RUNS, seed=SEED, rollouts=ROLLOUTS)
    assert [Path(c.scene or "").name for c in configs] == [s.name for s in SCENES]
    report = sw.sweep(configs, tmp_path / "suite.parquet", backend="local", batch_size=2, workers=2)
    # Rows per (scene, configuration, seed), the suite's fields with them.
    assert len(report.rows) == 2 * 2 * RUNS
    assert all("held_at_start" in t and "fidelity_first_try_succeeded" in t for r in report.rows for t in r["transports"])
    suite = report.suite().to_dict()
    theirs = cli_suite
    # The pooled figures: success rates and failures per run with their intervals.
    for way in ("without_projection", "with_projection"):
        for key in ("success_rate", "failures_per_run", "collision_failures_per_run", "reachability_failures_per_run"):
            close(suite["pooled"][way][key], theirs["pooled"][way][key], f"pooled.{way}.{key}")
    # And everything else the suite gives, per scene too (wall times aside).
    for row in ("pooled", *range(len(SCENES))):
        mine = suite["pooled"] if row == "pooled" else suite["scenes"][row]
        cli_row = theirs["pooled"] if row == "pooled" else theirs["scenes"][row]
        mine, cli_row = without_wall(mine), without_wall(cli_row)
        mine.pop("file")
        cli_row.pop("file")
        close(mine, cli_row, str(row))
    # The undeliverable milk fails both ways in every run.
    assert suite["scenes"][1]["without_projection"]["success_rate"]["value"] < 1.0


def test_a_suite_directory_is_a_grid_axis_of_its_scene_files(tmp_path: Path) -> None:
    scenes = REPO / "tests" / "scenes"
    files = sw.scene_files([scenes])
    assert files and all(f.endswith(".toml") for f in files) and files == sorted(files)
    # The robot descriptions and URDFs beside them are no scene files.
    assert not any("urdf" in Path(f).parts for f in files)
    configs = sw.grid(scene=[str(scenes), str(SCENES[0])], runs=2, rollouts=[1, 4])
    assert len(configs) == 2 * (len(files) + 1)
    assert sorted({c.scene for c in configs}) == sorted(str(Path(f).resolve()) for f in [*files, SCENES[0]])
    with pytest.raises(ValueError, match="grid"):
        sw.Configuration.of({"scene": str(scenes)})
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "robot.toml").write_text('name = "not a scene"\n')
    with pytest.raises(ValueError, match=f"no scene files under {empty}"):
        sw.grid(scene=str(empty))
    with pytest.raises(ValueError, match="no scene files under"):
        prospect.suite([empty], runs=1)
    with pytest.raises(FileNotFoundError, match="no such file"):
        prospect.suite([tmp_path / "missing"], runs=1)


def test_a_sweep_suite_needs_configurations_that_differ_in_scene_only() -> None:
    configs = sw.grid(scene=[str(SCENES[0])], runs=1, rollouts=[1, 2])
    report = sw.SweepReport(configurations=[sw.ConfigurationResult(c, None, None) for c in configs], out=None, runs=0, resumed_runs=0, wall_s=0.0, backend="local")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="differ in their scene only"):
        report.suite()

"""`to_dict()` of the Python results is what the CLI prints with `--json`:
the same keys and, the wall-clock times aside, the same values for the same
seed. Runs the `prospect` binary that `cargo test --workspace` (in the test
command) builds; without one it skips."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any, Optional

import pytest
from conftest import REPO

import prospect


def without_wall(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: without_wall(x) for k, x in v.items() if "wall" not in k}
    if isinstance(v, list):
        return [without_wall(x) for x in v]
    return v


def cli() -> Optional[Path]:
    # The CLI of the same build as the extension (scripts/test sets it).
    env = os.environ.get("PROSPECT_BIN")
    if env:
        return Path(env)
    targets = [Path(os.environ["CARGO_TARGET_DIR"])] if os.environ.get("CARGO_TARGET_DIR") else []
    targets.append(REPO / "target")
    for t in targets:
        for profile in ("release", "debug"):
            p = t / profile / "prospect"
            if p.is_file() and os.access(p, os.X_OK):
                return p
    found = shutil.which("prospect")
    return Path(found) if found else None


def cli_json(*args: str) -> Any:
    binary = cli()
    if binary is None:
        pytest.skip("no prospect binary built (cargo build -p prospect-cli)")
    out = subprocess.run([str(binary), *args, "--json"], capture_output=True, text=True, check=True, cwd=REPO)
    return json.loads(out.stdout)


def test_run_json() -> None:
    expected = cli_json("run", "--seed", "2", "--projection")
    got = prospect.run(seed=2, projection=prospect.ProjectionSettings()).to_dict()
    assert without_wall(got) == without_wall(expected)


def test_project_json() -> None:
    expected = cli_json("project", "--object", "cup", "--seed", "3", "--cost", "failures")
    got = prospect.project(object="cup", seed=3, projection=prospect.ProjectionSettings(cost="failures")).to_dict()
    assert without_wall(got) == without_wall(expected)


def test_experiment_json() -> None:
    expected = cli_json("experiment", "--runs", "2", "--seed", "4")
    got = prospect.experiment(runs=2, seed=4).to_dict()
    assert sorted(got) == sorted(expected)
    assert without_wall(got) == without_wall(expected)

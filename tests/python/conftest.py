"""Shared fixtures of the Python tests: the repository's assets and the
independent references (example-robot-data's real PR2, Pinocchio, coal).

A reference that is missing skips its tests, unless PROSPECT_REQUIRE_REFERENCES=1
(set by scripts/test), which makes it a failure.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import os
import sysconfig
from pathlib import Path
from types import ModuleType
from typing import Optional

import pytest

REPO = Path(__file__).resolve().parents[2]
ASSETS = REPO / "assets"
PR2_TOML = ASSETS / "robots" / "pr2" / "pr2.toml"
PR2_URDF = ASSETS / "robots" / "pr2" / "pr2.urdf"
BOXES12 = ASSETS / "kitchen" / "boxes12.urdf"
REAL_PR2_REL = Path("example-robot-data", "robots", "pr2_description", "urdf", "pr2.urdf")


def references_required() -> bool:
    return os.environ.get("PROSPECT_REQUIRE_REFERENCES", "") == "1"


def missing(what: str) -> None:
    """Skips, or fails when the references are required."""
    if references_required():
        pytest.fail(f"{what} is missing and PROSPECT_REQUIRE_REFERENCES=1")
    pytest.skip(f"{what} is missing")


def _share_candidates() -> list[Path]:
    out = []
    env = os.environ.get("PROSPECT_EXAMPLE_ROBOT_DATA")
    if env:
        out.append(Path(env))
    # The installed example-robot-data wheel: its files live in cmeel.prefix/share.
    try:
        dist = importlib.metadata.distribution("example-robot-data")
        for f in dist.files or []:
            parts = Path(str(f)).parts
            if "share" in parts and str(f).endswith(str(REAL_PR2_REL)):
                p = Path(str(dist.locate_file(f)))
                out.append(p.parents[len(REAL_PR2_REL.parts) - 1])
                break
    except importlib.metadata.PackageNotFoundError:
        pass
    # Older wheels ship a Python module that knows its model directory.
    try:
        erd = importlib.import_module("example_robot_data")
        model_dir = getattr(getattr(erd, "path", None), "EXAMPLE_ROBOT_DATA_MODEL_DIR", None)
        if model_dir:
            out.append(Path(model_dir).parents[1])
    except ImportError:
        pass
    out.append(Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share")
    return out


def find_real_pr2() -> Optional[Path]:
    for share in _share_candidates():
        p = share / REAL_PR2_REL
        if p.is_file():
            return p
    return None


@pytest.fixture(scope="session")
def real_pr2_urdf() -> Path:
    p = find_real_pr2()
    if p is None:
        missing("example-robot-data's pr2.urdf (set PROSPECT_EXAMPLE_ROBOT_DATA to its share dir)")
    assert p is not None
    return p


def reference_module(name: str) -> ModuleType:
    try:
        return importlib.import_module(name)
    except ImportError:
        missing(f"the Python module {name!r}")
        raise


@pytest.fixture(scope="session")
def pin() -> ModuleType:
    return reference_module("pinocchio")


@pytest.fixture(scope="session")
def coal() -> ModuleType:
    return reference_module("coal")


@pytest.fixture(scope="session")
def real_pr2(real_pr2_urdf: Path):  # type: ignore[no-untyped-def]
    import prospect

    return prospect.Robot.from_urdf(real_pr2_urdf)

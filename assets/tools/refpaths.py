"""Where the reference models live (read-only inputs of the generators and checks).

The real PR2 description comes from example-robot-data (PyPI `example-robot-data`,
BSD, upstream pr2/pr2_common). Nothing from it is copied into assets/: the generators
read its numbers (joint origins, axes, limits, mimic) and the extents of its meshes.
Set PR2_REF_URDF to point at another copy of pr2.urdf.
"""

from __future__ import annotations

import glob
import os
import sys
from pathlib import Path

ASSETS = Path(__file__).resolve().parent.parent


def reference_pr2_urdf() -> Path:
    env = os.environ.get("PR2_REF_URDF")
    if env:
        return Path(env)
    try:  # example-robot-data's python helper, when importable
        from example_robot_data.robots_loader import getModelPath  # type: ignore

        return Path(getModelPath("pr2_description/urdf/pr2.urdf")) / "pr2_description/urdf/pr2.urdf"
    except Exception:
        pass
    pattern = "lib/python*/site-packages/cmeel.prefix/share/example-robot-data/robots/pr2_description/urdf/pr2.urdf"
    for root in {sys.prefix, sys.base_prefix}:
        hits = sorted(glob.glob(os.path.join(root, pattern)))
        if hits:
            return Path(hits[0])
    raise FileNotFoundError(
        "reference pr2.urdf not found: `pip install example-robot-data pin` into this "
        "interpreter's environment, or set PR2_REF_URDF"
    )


def reference_pr2_dir() -> Path:
    return reference_pr2_urdf().parent.parent


def reference_pr2_srdf() -> Path:
    return reference_pr2_dir() / "srdf" / "pr2.srdf"


def resolve_ref_mesh(filename: str) -> Path:
    prefix = "package://example-robot-data/robots/pr2_description/"
    if filename.startswith(prefix):
        return reference_pr2_dir() / filename[len(prefix):]
    return reference_pr2_dir() / filename

"""The typed stubs (python/prospect/_native.pyi) match the native module,
as mypy.stubtest sees it; stubtest-allowlist.txt says why for each exception."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

from conftest import missing

HERE = Path(__file__).resolve().parent


def test_stubs_match_the_native_module() -> None:
    if importlib.util.find_spec("mypy") is None:
        missing("mypy (for mypy.stubtest)")
    cmd = [sys.executable, "-m", "mypy.stubtest", "prospect._native", "--allowlist", str(HERE / "stubtest-allowlist.txt")]
    run = subprocess.run(cmd, capture_output=True, text=True, cwd=HERE)
    assert run.returncode == 0, run.stdout + run.stderr

"""The example in the package docstring (help(prospect)) runs."""

from __future__ import annotations

import os
import textwrap

from conftest import REPO

import prospect


def test_package_docstring_example_runs(capsys) -> None:  # type: ignore[no-untyped-def]
    assert prospect.__doc__ is not None
    lines = prospect.__doc__.split("::", 1)[1].splitlines()
    code = textwrap.dedent("\n".join(line for line in lines if line.startswith("    ") or not line.strip()))
    cwd = os.getcwd()
    os.chdir(REPO)
    try:
        exec(compile(code, "prospect.__doc__", "exec"), {})
    finally:
        os.chdir(cwd)
    assert capsys.readouterr().out.startswith("[")

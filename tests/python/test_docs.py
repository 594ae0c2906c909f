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


def test_function_docstring_examples_run() -> None:
    """The examples in the docstrings of run, project, experiment, suite and
    ProjectionSettings (a Python backend, a Python cost function, an
    experiment, a suite of scene files, the defaults and a refused value)
    run as written, in the repository (the suite's scene is a file of it)."""
    import doctest

    cwd = os.getcwd()
    os.chdir(REPO)
    try:
        for f in (prospect.run, prospect.project, prospect.experiment, prospect.suite, prospect.ProjectionSettings):
            assert f.__doc__ is not None and ">>>" in f.__doc__, f.__name__
            runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
            for test in doctest.DocTestFinder().find(f, f.__name__, globs={"prospect": prospect}):
                runner.run(test)
            assert runner.failures == 0 and runner.tries > 0, f.__name__
    finally:
        os.chdir(cwd)

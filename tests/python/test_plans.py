"""Plans from Python: run, project and experiment with results as Python
objects whose to_dict() has the CLI's --json keys; Ctrl-C stops an
experiment; the GIL is released while Rust works."""

from __future__ import annotations

import json
import math
import os
import signal
import threading
import time
from typing import Any

import pytest

import prospect
from prospect import _native


def without_wall(v: Any) -> Any:
    """`v` without its wall-clock times (they differ from run to run)."""
    if isinstance(v, dict):
        return {k: without_wall(x) for k, x in v.items() if k not in ("wall_ms", "wall_ns", "wall_s")}
    if isinstance(v, list):
        return [without_wall(x) for x in v]
    return v


PAPER_DEFAULTS = prospect.ProjectionSettings()


@pytest.fixture(scope="module")
def scene() -> prospect.Scene:
    return prospect.Scene.breakfast()


def test_run_with_and_without_projection(scene: prospect.Scene) -> None:
    plain = prospect.run(scene, seed=3)
    projected = prospect.run(scene, seed=3, projection=PAPER_DEFAULTS)
    for r in (plain, projected):
        assert isinstance(r, prospect.ScenarioRun) and r.seed == 3
        assert [t.object for t in r.transports] == [t["object"] for t in scene.transports]
        assert r.sim_time_s > 0 and len(r.tree) > 10
        assert r.tree.root.name == "breakfast"
    assert not plain.projection and plain.projections == [] and all(t.projection is None for t in plain.transports)
    assert projected.projection and len(projected.projections) >= len(scene.transports)
    for t in projected.transports:
        assert t.projection is not None and 1 <= t.projection.rollouts <= 16
        if t.success:
            assert t.arm in ("left", "right") and t.grasp
    # Seeded: the same seed gives the same run.
    again = prospect.run(scene, seed=3, projection=PAPER_DEFAULTS)
    strip = lambda r: [(t.object, t.success, t.failure, t.all_failures, t.arm, t.grasp) for t in r.transports]  # noqa: E731
    assert strip(again) == strip(projected) and again.sim_time_s == projected.sim_time_s


def test_run_to_dict_is_the_cli_json(scene: prospect.Scene) -> None:
    r = prospect.run(scene, seed=2, projection=PAPER_DEFAULTS)
    d = r.to_dict()
    json.dumps(d)  # plain JSON
    native, tree, _ = _native.run(scene, seed=2, projection=PAPER_DEFAULTS)
    native["task_tree"] = tree.to_dict()["nodes"]
    # The same keys everywhere as `prospect run --json` (serde of ScenarioRun plus task_tree).
    assert sorted(d) == ["projection", "seed", "sim_time_s", "task_tree", "transports", "wall_ms"]
    assert sorted(d["transports"][0]) == sorted(native["transports"][0])
    assert sorted(d["transports"][0]["projection"]) == ["chosen", "rollouts", "successful_rollouts", "wall_ms"]
    # Equal but for wall-clock times.
    assert without_wall(d) == without_wall(native)


def test_project(scene: prospect.Scene) -> None:
    record = prospect.project(scene, "milk", seed=4)
    assert record.object == "milk" and record.cost_function == "distance"
    assert 4 <= len(record.rollouts) <= 16 and [r.index for r in record.rollouts] == list(range(len(record.rollouts)))
    assert record.chosen is not None
    best = record.rollouts[record.chosen]
    assert best.success and best.cost == min(r.cost for r in record.rollouts if r.cost is not None)
    assert record.chosen_parameters == best.parameters and best.parameters is not None
    assert best.parameters.arm in ("left", "right")
    assert best.parameters.grasp_turn == 0.0  # a milk carton's grasps do not turn
    bowl = prospect.project(scene, "bowl", seed=4).chosen_parameters
    assert bowl is not None and -math.pi <= bowl.grasp_turn <= math.pi
    assert best.tree is not None and best.tree.successful_fetch_and_deliver_params()
    d = record.to_dict()
    assert sorted(d) == ["chosen", "cost_function", "object", "rollouts", "wall_ms"]
    assert "tree" not in d["rollouts"][0]
    native, _ = _native.project(scene, "milk", seed=4)
    assert sorted(native["rollouts"][0]) == sorted(d["rollouts"][0])
    with pytest.raises(prospect.SceneError, match='no object named "teapot"'):
        prospect.project(scene, "teapot")


def test_project_pose_margin_and_deadline(scene: prospect.Scene) -> None:
    # A passed deadline runs the first batch only, every rollout failing at its first motion; a
    # run with it falls back to the plans' own reasoning.
    late = prospect.project(scene, "milk", seed=4, projection=prospect.ProjectionSettings(deadline=0))
    assert late.chosen is None and len(late.rollouts) == 4
    assert all(not r.success and r.outcome is not None for r in late.rollouts)
    assert len(prospect.run(scene, seed=4, projection=prospect.ProjectionSettings(deadline=0)).transports) == 5
    # A deadline nothing reaches, and the default margin spelt out, change nothing.
    same = prospect.project(scene, "milk", seed=4, projection=prospect.ProjectionSettings(deadline=3_600.0, pose_margin_m=0.05))
    plain = prospect.project(scene, "milk", seed=4)
    assert [(r.success, r.parameters) for r in same.rollouts] == [(r.success, r.parameters) for r in plain.rollouts]
    assert prospect.project(scene, "milk", seed=4, projection=prospect.ProjectionSettings(pose_margin_m=0.0)).chosen is not None  # the paper's projection


def test_project_threads(scene: prospect.Scene) -> None:
    # One thread runs every rollout on a pool of one; the result is the same as on every core.
    alone = prospect.project(scene, "cup", seed=7, projection=prospect.ProjectionSettings(threads=1))
    shared = prospect.project(scene, "cup", seed=7)
    assert all(r.wall_thread == 0 for r in alone.rollouts)
    assert [(r.success, r.parameters, r.failures) for r in alone.rollouts] == [
        (r.success, r.parameters, r.failures) for r in shared.rollouts
    ]
    assert alone.chosen == shared.chosen
    assert len(prospect.run(scene, seed=7, projection=prospect.ProjectionSettings(threads=1)).transports) == 5


def test_experiment(scene: prospect.Scene) -> None:
    seen: list[tuple[int, int]] = []
    report = prospect.experiment(scene, runs=3, seed=5, run_threads=2, progress=lambda done, total: seen.append((done, total)))
    assert report.runs == 3 and report.rollouts == 4 and report.cost == "distance"
    for s in (report.without_projection, report.with_projection):
        assert 0.0 <= s.success_rate.value <= 1.0 and s.success_rate.n == 3 * len(scene.transports)
        assert set(s.per_object) == {t["object"] for t in scene.transports}
    assert report.with_projection.projection_wall_ms_per_object is not None
    assert report.without_projection.projection_wall_ms_per_object is None
    assert report.first_with.projection and not report.first_without.projection
    assert seen and seen[-1] == (6, 6) and all(a < b for (a, _), (b, _) in zip(seen, seen[1:]))
    d = report.to_dict()
    json.dumps(d)
    assert sorted(d) == ["cost", "rollouts", "runs", "seed", "wall_s", "with_projection", "without_projection"]
    assert "projection_wall_ms_per_object" not in d["without_projection"]
    assert "per_object" not in d["with_projection"]["per_object"]["milk"]
    # One thread gives the same figures as two.
    one = prospect.experiment(scene, runs=3, seed=5, run_threads=1)
    assert one.with_projection.failures_per_run == report.with_projection.failures_per_run
    assert one.without_projection.success_rate == report.without_projection.success_rate
    with pytest.raises(ValueError):
        prospect.experiment(scene, runs=0)


def test_ctrl_c_stops_an_experiment_cleanly(scene: prospect.Scene) -> None:
    # Python turns SIGINT into KeyboardInterrupt only if it was not ignored
    # when Python started, and a job that a non-interactive shell starts in
    # the background starts with it ignored: then this test waited for all
    # 200,000 runs. Ctrl-C on a terminal is what it is about, so it installs
    # Python's usual handler for the time of the test.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            prospect.experiment(scene, runs=100_000, run_threads=1)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    # 200,000 runs would take hours: it stopped within a few runs of the signal.
    assert time.perf_counter() - start < 30
    # And prospect still works afterwards.
    assert prospect.experiment(scene, runs=1, run_threads=1).runs == 1


def test_experiment_releases_the_gil(scene: prospect.Scene) -> None:
    done = threading.Event()

    def work() -> None:
        prospect.experiment(scene, runs=4, run_threads=1)
        done.set()

    t = threading.Thread(target=work)
    ticks = 0
    t.start()
    while not done.is_set():
        ticks += 1
    t.join()
    assert ticks > 1000


def test_an_error_in_the_progress_callback_stops_the_experiment(scene: prospect.Scene) -> None:
    def progress(done: int, total: int) -> None:
        raise RuntimeError(f"progress bar broke at {done} of {total}")

    start = time.perf_counter()
    with pytest.raises(RuntimeError, match="progress bar broke"):
        prospect.experiment(scene, runs=100_000, run_threads=1, progress=progress)
    assert time.perf_counter() - start < 30

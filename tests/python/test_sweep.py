"""Sweeps (issue 10): the same sweep on Ray and on a local process pool
gives identical statistics, equal to prospect.experiment's; a worker killed
mid-sweep loses no run; a resumed sweep skips what is done; one Parquet row
per run."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path
from typing import Any, Iterator, List

import pytest
from conftest import missing

import prospect
from prospect import sweeps as sw


def need(module: str) -> Any:
    try:
        return __import__(module)
    except ImportError:
        missing(f"the Python module {module!r}")


@pytest.fixture(scope="module")
def ray() -> Iterator[Any]:
    ray = need("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


CONFIGS = sw.grid(runs=6, rollouts=[1, 4], seed=7)


def stats(report: sw.SweepReport) -> List[Any]:
    """The statistics without wall-clock times."""
    out = []
    for c in report.configurations:
        d = c.to_dict()
        for way in ("without_projection", "with_projection"):
            d[way].pop("projection_wall_ms_per_object", None)
            for o in d[way].get("per_object", {}).values():
                o.pop("projection_wall_ms_per_object", None)
        out.append(d)
    return out


def test_grid_and_configurations() -> None:
    g = sw.grid(rollouts=[1, 4], cost=["distance", "failures"], runs=10)
    assert len(g) == 4 and {(c.projection.rollouts, c.projection.cost) for c in g} == {(1, "distance"), (1, "failures"), (4, "distance"), (4, "failures")}
    assert len({c.key for c in g}) == 4 and sw.Configuration.of({"runs": 10, "rollouts": 1}).key == g[0].key
    with pytest.raises(ValueError, match="unknown configuration keys"):
        sw.Configuration.of({"rolouts": 4})
    with pytest.raises(ValueError, match="cost"):
        sw.Configuration.of({"cost": "cheapest"})
    with pytest.raises(ValueError, match="twice"):
        sw.sweep([g[0], g[0]], backend="local")


def test_local_sweep_equals_the_experiment(tmp_path: Path) -> None:
    need("pyarrow")
    out = tmp_path / "local.parquet"
    report = sw.sweep(CONFIGS, out, backend="local", batch_size=2, workers=2)
    assert report.runs == 2 * 2 * 6 and report.resumed_runs == 0 and report.backend == "local"
    # The statistics of prospect.experiment, for the same seeds.
    for c in report.configurations:
        e = prospect.experiment(runs=c.config.runs, seed=c.config.seed, projection=c.config.projection, run_threads=2)
        for way in ("without_projection", "with_projection"):
            mine, theirs = getattr(c, way).to_dict(), getattr(e, way).to_dict()
            for d in (mine, theirs):
                d.pop("projection_wall_ms_per_object", None)
                for o in d.get("per_object", {}).values():
                    o.pop("projection_wall_ms_per_object", None)
            assert mine == theirs, way
    # One Parquet row per run.
    import pyarrow.parquet as pq

    table = pq.read_table(out)
    assert table.num_rows == 24 and not (tmp_path / "local.parquet.parts").exists()
    rows = table.to_pylist()
    assert len({(r["config"], r["run"], r["projection"]) for r in rows}) == 24
    assert all(len(r["transports"]) == 5 and r["delivered"] == sum(t["success"] for t in r["transports"]) for r in rows)


def test_resume_skips_finished_configurations(tmp_path: Path) -> None:
    need("pyarrow")
    out = tmp_path / "resume.parquet"
    first = sw.sweep(CONFIGS[:1], out, backend="local", batch_size=3, workers=2)
    assert first.runs == 12
    both = sw.sweep(CONFIGS, out, backend="local", batch_size=3, workers=2)
    assert both.resumed_runs == 12 and both.runs == 12
    again = sw.sweep(CONFIGS, out, backend="local", batch_size=3, workers=2)
    assert again.runs == 0 and again.resumed_runs == 24
    assert stats(again) == stats(both)
    # An interrupted sweep: parts of finished tasks survive and are not run again.
    part_out = tmp_path / "parts.parquet"
    calls: List[int] = []

    def stop_after_two(done: int, total: int) -> None:
        calls.append(done)
        if len(calls) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sw.sweep(CONFIGS, part_out, backend="local", batch_size=3, workers=1, progress=stop_after_two)
    parts = list((tmp_path / "parts.parquet.parts").glob("*.parquet"))
    assert len(parts) >= 2
    resumed = sw.sweep(CONFIGS, part_out, backend="local", batch_size=3, workers=2)
    assert resumed.resumed_runs >= 6 and resumed.runs + resumed.resumed_runs == 24
    assert stats(resumed) == stats(both)


def test_ray_sweep_equals_the_local_one(ray: Any, tmp_path: Path) -> None:
    need("pyarrow")
    on_ray = sw.sweep(CONFIGS, tmp_path / "ray.parquet", backend="ray", batch_size=2)
    local = sw.sweep(CONFIGS, tmp_path / "local.parquet", backend="local", batch_size=2, workers=2)
    assert on_ray.backend == "ray" and on_ray.runs == 24
    assert stats(on_ray) == stats(local)


def ray_task_pids() -> List[int]:
    """Ray workers running a sweep task (their process title is ray::_task)."""
    pids = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            cmd = (d / "cmdline").read_bytes()
        except OSError:
            continue
        if cmd.startswith(b"ray::_task"):
            pids.append(int(d.name))
    return pids


def test_a_killed_ray_worker_loses_no_run(ray: Any, tmp_path: Path) -> None:
    need("pyarrow")
    configs = sw.grid(runs=8, rollouts=4, seed=11)
    result: List[sw.SweepReport] = []
    t = threading.Thread(target=lambda: result.append(sw.sweep(configs, tmp_path / "killed.parquet", backend="ray", batch_size=4)))
    t.start()
    killed = None
    deadline = time.time() + 120
    while killed is None and t.is_alive() and time.time() < deadline:
        pids = ray_task_pids()
        if pids:
            os.kill(pids[0], signal.SIGKILL)
            killed = pids[0]
        time.sleep(0.05)
    t.join()
    assert killed is not None, "no Ray task was running to kill"
    report = result[0]
    rows = report.rows
    assert len(rows) == 16 and len({(r["run"], r["projection"]) for r in rows}) == 16
    local = sw.sweep(configs, tmp_path / "again.parquet", backend="local", batch_size=4, workers=2)
    assert stats(report) == stats(local)

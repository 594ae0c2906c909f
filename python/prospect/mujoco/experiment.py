"""The breakfast experiment in the MuJoCo reality: `runs` scenario runs
without projection and `runs` with it, on the same seeds as `prospect
experiment` (`derive_run_seed`), each judged by physics (an object is
delivered when it rests upright within 10 cm of its target after
settling). The report has the keys of `prospect experiment --json`."""

from __future__ import annotations

import time
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple

from prospect.mujoco.convert import convert
from prospect.mujoco.reality import MujocoReality


def scenario_run(scene: Any, converted: Any, seed: int, projection: Any) -> Tuple[Any, Dict[str, Any]]:
    """One scenario run in MuJoCo: (the `ScenarioRun` as prospect saw it,
    the run's row with each transport's `success` judged by physics and the
    physics failures raised, by class, under `physics_failures`)."""
    import prospect

    reality = MujocoReality(scene, converted, seed)
    started = time.perf_counter()
    run = prospect.run(scene, seed=seed, projection=projection, backend=reality)
    delivered = reality.delivered(scene.transports)
    wall_ms = (time.perf_counter() - started) * 1000.0
    transports: List[Dict[str, Any]] = []
    for t in run.transports:
        p, f = t.projection, t.fidelity
        transports.append(
            {
                "object": t.object,
                "success": delivered.get(t.object, False),
                "failure": t.failure,
                "collision_failures": t.collision_failures,
                "reachability_failures": t.reachability_failures,
                "all_failures": t.all_failures,
                "sim_time_s": t.sim_time_s,
                "arm": t.arm,
                "grasp": t.grasp,
                "projection_rollouts": p.rollouts if p else None,
                "projection_successful_rollouts": p.successful_rollouts if p else None,
                "projection_wall_ms": p.wall_ms if p else None,
                "held_at_start": list(t.held_at_start),
                "fidelity_first_try_succeeded": f["first_try_succeeded"] if f else None,
                "fidelity_reality_failure": f["reality_failure"] if f else None,
                "fidelity_foreseen": f["foreseen"] if f else None,
            }
        )
    row = {
        "run_seed": seed,
        "projection": projection is not None,
        "transports": transports,
        "delivered": sum(1 for t in transports if t["success"]),
        "wall_ms": wall_ms,
        "sim_time_s": float(reality.d.time),
        "physics_failures": dict(reality.raised),
    }
    return run, row


def experiment(
    scene: Any = None,
    runs: int = 100,
    *,
    seed: int = 1,
    projection: Any = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> Tuple[Dict[str, Any], List[Dict[str, Any]], List[Any]]:
    """Runs the experiment in MuJoCo: (the report as `prospect experiment
    --json` has it, plus `physics_failures` and `wall_s_per_run` per way;
    the rows of every run; the first `ScenarioRun` of each way)."""
    import prospect
    from prospect import _native
    from prospect.sweeps import summarise

    if scene is None:
        scene = prospect.Scene.breakfast()
    if projection is None:
        projection = prospect.ProjectionSettings()
    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise ValueError(f"runs must be an int >= 1, got {runs!r}")
    converted = convert(scene.file)
    started = time.perf_counter()
    rows: Dict[bool, List[Dict[str, Any]]] = {False: [], True: []}
    first: List[Any] = []
    done, total = 0, 2 * runs
    for with_projection in (False, True):
        for i in range(runs):
            s = _native.derive_run_seed(seed, i)
            run, row = scenario_run(scene, converted, s, projection if with_projection else None)
            row["run"] = i
            rows[with_projection].append(row)
            if i == 0:
                first.append(run)
            done += 1
            if progress is not None:
                progress(done, total)
    report: Dict[str, Any] = {
        "runs": runs,
        "seed": seed,
        "rollouts": projection.rollouts,
        "cost": projection.cost if isinstance(projection.cost, str) else getattr(projection.cost, "__name__", "custom"),
        "without_projection": summarise(rows[False]).to_dict(),
        "with_projection": summarise(rows[True]).to_dict(),
        "wall_s": time.perf_counter() - started,
        "reality": "mujoco",
    }
    for key, way in (("without_projection", False), ("with_projection", True)):
        failures: Dict[str, int] = {}
        for r in rows[way]:
            for k, v in r["physics_failures"].items():
                failures[k] = failures.get(k, 0) + v
        report[key]["physics_failures"] = dict(sorted(failures.items()))
        report[key]["wall_s_per_run"] = sum(r["wall_ms"] for r in rows[way]) / 1000.0 / len(rows[way])
    return report, rows[False] + rows[True], first


def report_object(report: Mapping[str, Any], first: List[Any]) -> Any:
    """The report as a `prospect.ExperimentReport`."""
    from prospect.results import ExperimentReport

    return ExperimentReport.from_dict(report, first[0], first[1])

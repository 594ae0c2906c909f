"""Sweeps: many experiment configurations, on Ray or on a local process pool,
with one Parquet row per scenario run.

A configuration is what `prospect.experiment` runs: `runs` scenario runs
without projection and `runs` with it, paired by seed (run i uses
`derive_run_seed(seed, i)` both ways, exactly as the CLI's experiment), with
the `ProjectionSettings` `projection` (its cost a name, "distance" or
"failures"; its `reproject`, if set, applies to the runs with projection),
on the scene file `scene` (None: the built-in breakfast scene). `grid` and
`Configuration.of` take the fields of `ProjectionSettings` as keys too::

    import prospect
    configs = prospect.grid(rollouts=[1, 4], cost=["distance", "failures"], runs=100)
    report = prospect.sweep(configs, "sweep.parquet")     # Ray if installed, else local
    print(report)                                         # one row per configuration
    for c in report.configurations:
        print(c.config, c.with_projection.success_rate)

Each task is a batch of seeds of one configuration and one way of running,
run through the Rust core with the GIL released (`batch_size` runs a task).
On Ray (`pip install .[ray]`; `ray.init()` first, or the sweep starts a
local cluster) a task whose worker dies is retried by Ray; without Ray the
same tasks run on a `concurrent.futures` process pool, with identical
results for the same seeds.

A suite too large for one machine is a grid whose `scene` axis is scene
files or suite directories (each directory stands for its scene files, as
`prospect suite` finds them)::

    configs = prospect.grid(scene=["suite/", "assets/scenes/breakfast.toml"], runs=30)
    report = prospect.sweep(configs, "suite.parquet")     # rows per (scene, configuration, seed)
    print(report.suite())                                 # the pooled figures of `prospect suite`

`SweepReport.suite()` pools the rows exactly as `prospect suite` does (the
same Rust statistics, on the same samples in the same order).

Every finished task is written at once to `<out>.parts/`, and when the sweep
ends the parts are merged into the single Parquet file `out` (read it with
pandas, polars or DuckDB). A sweep that is started again with the same
`out` skips the tasks whose runs are already there (in `out` or in its
parts): an interrupted sweep resumes, and configurations already finished
are not run again.
"""

from __future__ import annotations

import concurrent.futures
import hashlib
import itertools
import json
import os
import time
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from prospect.results import Estimate, FidelitySummary, SceneRow, Summary, SuiteReport, _ci, _comparison, _ratio, _table
from prospect.settings import COST_NAMES, ProjectionSettings

__all__ = ["Configuration", "ConfigurationResult", "SweepReport", "grid", "pool_suite", "scene_files", "sweep"]

#: The fields of `ProjectionSettings`, keys of a configuration too.
PROJECTION_KEYS: Tuple[str, ...] = tuple(f.name for f in fields(ProjectionSettings))


def _projection_dict(p: ProjectionSettings) -> Dict[str, Any]:
    """The fields of `p` as plain values (`reproject` as a list)."""
    d = {k: getattr(p, k) for k in PROJECTION_KEYS}
    if d["reproject"] is not None:
        d["reproject"] = list(d["reproject"])
    return d


#: The keys of a configuration and their defaults (those of `prospect experiment`).
DEFAULTS: Dict[str, Any] = {"scene": None, "runs": 100, "seed": 1, **_projection_dict(ProjectionSettings())}


@dataclass(frozen=True)
class Configuration:
    """One experiment configuration of a sweep (see the module docstring)."""

    scene: Optional[str] = None
    runs: int = 100
    seed: int = 1
    projection: ProjectionSettings = ProjectionSettings()

    def __post_init__(self) -> None:
        if self.runs < 1:
            raise ValueError("a configuration needs runs >= 1")
        if not isinstance(self.projection, ProjectionSettings):
            raise TypeError(f"a configuration's projection must be a prospect.ProjectionSettings, got {self.projection!r}")
        if not isinstance(self.projection.cost, str):
            names = ", ".join(f'"{n}"' for n in COST_NAMES)
            raise ValueError(f"a sweep's cost must be a name ({names}), for its configurations go to other processes; got {self.projection.cost!r}")

    @staticmethod
    def of(value: Union["Configuration", Mapping[str, Any]]) -> "Configuration":
        """A configuration from a dict of the keys of `DEFAULTS`, and
        `projection` (a `ProjectionSettings` that the fields given beside it
        change); an unknown key is an error."""
        if isinstance(value, Configuration):
            return value
        unknown = set(value) - set(DEFAULTS) - {"projection"}
        if unknown:
            raise ValueError(f"unknown configuration keys {sorted(unknown)} (keys: {', '.join(DEFAULTS)}, projection)")
        projection = value.get("projection", ProjectionSettings())
        if not isinstance(projection, ProjectionSettings):
            raise TypeError(f"a configuration's projection must be a prospect.ProjectionSettings, got {projection!r}")
        changes = {k: value[k] for k in PROJECTION_KEYS if k in value}
        scene = value.get("scene")
        if scene is not None and Path(scene).is_dir():
            raise ValueError(f"{scene}: a directory of scenes is many configurations: give it to grid(scene=...)")
        return Configuration(
            scene=None if scene is None else str(Path(scene).resolve()),
            runs=int(value.get("runs", DEFAULTS["runs"])),
            seed=int(value.get("seed", DEFAULTS["seed"])),
            projection=replace(projection, **changes) if changes else projection,
        )

    def to_dict(self) -> Dict[str, Any]:
        """The keys of `DEFAULTS` (the projection's fields flat), as plain values."""
        return {"scene": self.scene, "runs": self.runs, "seed": self.seed, **_projection_dict(self.projection)}

    @property
    def key(self) -> str:
        """A stable identifier: a hash of the configuration."""
        text = json.dumps(self.to_dict(), sort_keys=True)
        return hashlib.sha1(text.encode()).hexdigest()[:16]


def scene_files(paths: Iterable[Union[str, "os.PathLike[str]"]]) -> List[str]:
    """The scene files under `paths`, as `prospect suite PATH...` finds
    them: a file is taken as it is; a directory stands for the scene files
    below it (recursively, in path order; other TOML files, such as a robot
    description beside generated scenes, are skipped)."""
    from prospect import _native

    def collect(d: Path, out: List[str]) -> None:
        for p in sorted(d.iterdir(), key=lambda x: os.fsencode(x.name)):
            if p.is_dir():
                collect(p, out)
            elif p.suffix == ".toml" and _native.is_scene_file(str(p)):
                out.append(str(p))

    files: List[str] = []
    for path in paths:
        p = Path(path)
        if p.is_file():
            files.append(str(p))
            continue
        if not p.is_dir():
            raise FileNotFoundError(f"{p}: no such file or directory")
        before = len(files)
        collect(p, files)
        if len(files) == before:
            raise ValueError(f"no scene files under {p}")
    return files


def grid(**axes: Any) -> List[Configuration]:
    """Every combination of the values of the axes given as lists (a value
    that is not a list is fixed), with the keys of `Configuration.of`:
    `grid(rollouts=[1, 4], runs=50)`, or `grid(projection=[a, b])` for
    `ProjectionSettings` `a` and `b`. A `reproject` of `(metres, radians)`
    is one value, not an axis: give a list of them to vary it. A `scene`
    that is a directory (a suite) is the axis of its scene files (see
    `scene_files`)."""
    names = list(axes)
    values = [v if isinstance(v, list) or (isinstance(v, tuple) and k != "reproject") else [v] for k, v in axes.items()]
    if "scene" in axes:
        i = names.index("scene")
        scenes: List[Any] = []
        for v in values[i]:
            scenes += [v] if v is None or not Path(v).is_dir() else scene_files([v])
        values[i] = scenes
    return [Configuration.of(dict(zip(names, combo))) for combo in itertools.product(*values)]


# --- the unit of work ------------------------------------------------------

_SCENES: Dict[Optional[str], Any] = {}


def _scene(path: Optional[str]) -> Any:
    """The scene of a worker process, loaded once."""
    from prospect import _native

    if path not in _SCENES:
        _SCENES[path] = _native.Scene.breakfast() if path is None else _native.Scene.load(path)
    return _SCENES[path]


def _rows(config: Configuration, projection: bool, start: int, stop: int, threads: Optional[int]) -> List[Dict[str, Any]]:
    """Runs `start..stop` of `config`, one way: one row per run."""
    from prospect import _native

    seeds = [_native.derive_run_seed(config.seed, i) for i in range(start, stop)]
    runs = _native.scenario_runs(
        _scene(config.scene),
        seeds,
        projection=config.projection if projection else None,
        run_threads=threads,
    )
    out = []
    for i, r in zip(range(start, stop), runs):
        transports = []
        for t in r["transports"]:
            p, f = t.get("projection"), t.get("fidelity")
            transports.append(
                {
                    "object": t["object"],
                    "success": t["success"],
                    "failure": t["failure"],
                    "collision_failures": t["collision_failures"],
                    "reachability_failures": t["reachability_failures"],
                    "all_failures": t["all_failures"],
                    "sim_time_s": t["sim_time_s"],
                    "arm": t["arm"],
                    "grasp": t["grasp"],
                    "projection_rollouts": p["rollouts"] if p else None,
                    "projection_successful_rollouts": p["successful_rollouts"] if p else None,
                    "projection_wall_ms": p["wall_ms"] if p else None,
                    "held_at_start": list(t["held_at_start"]),
                    "fidelity_first_try_succeeded": f["first_try_succeeded"] if f else None,
                    "fidelity_reality_failure": f["reality_failure"] if f else None,
                    "fidelity_foreseen": f["foreseen"] if f else None,
                }
            )
        out.append(
            {
                "config": config.key,
                **{f"config_{k}": v for k, v in config.to_dict().items()},
                "run": i,
                "run_seed": r["seed"],
                "projection": projection,
                "transports": transports,
                "delivered": sum(t["success"] for t in transports),
                "collision_failures": sum(t["collision_failures"] for t in transports),
                "reachability_failures": sum(t["reachability_failures"] for t in transports),
                "all_failures": sum(t["all_failures"] for t in transports),
                "sim_time_s": r["sim_time_s"],
                "wall_ms": r["wall_ms"],
            }
        )
    return out


def _task(config: Dict[str, Any], projection: bool, start: int, stop: int, threads: Optional[int]) -> List[Dict[str, Any]]:
    """A task of the sweep (picklable arguments only)."""
    return _rows(Configuration.of(config), projection, start, stop, threads)


# --- statistics ------------------------------------------------------------


def _mean(samples: Sequence[float]) -> Estimate:
    """`Estimate::mean` of the Rust crate (a seeded bootstrap percentile
    interval), called through the native module so that a sweep's means
    equal `prospect experiment`'s for the same samples in the same order."""
    from prospect import _native

    return Estimate.from_dict(_native.estimate_mean([float(x) for x in samples]))


def _proportion(successes: int, trials: int) -> Estimate:
    """`Estimate::proportion` (Wilson score interval) of the Rust crate."""
    from prospect import _native

    return Estimate.from_dict(_native.estimate_proportion(successes, trials))


def _fidelity(transports: Sequence[Mapping[str, Any]]) -> FidelitySummary:
    """`FidelitySummary::of` the transports' fidelity (those with one)."""
    succeeded, foreseen = 0, 0
    unforeseen: Dict[str, int] = {}
    judged = [t for t in transports if t.get("fidelity_first_try_succeeded") is not None]
    for t in judged:
        if t["fidelity_first_try_succeeded"]:
            succeeded += 1
        elif t["fidelity_foreseen"]:
            foreseen += 1
        else:
            name = t["fidelity_reality_failure"] or "none"
            unforeseen[name] = unforeseen.get(name, 0) + 1
    return FidelitySummary(
        transports=len(judged),
        first_try_success_rate=_proportion(succeeded, len(judged)),
        unforeseen=dict(sorted(unforeseen.items())),
        foreseen=foreseen,
    )


def summarise(
    rows: Sequence[Mapping[str, Any]], object: Optional[str] = None, *, ordered: bool = False, per_object: bool = True
) -> Summary:
    """The statistics of `prospect experiment` over run rows of one way of
    running, ordered by run (per object when `object` is given, and for
    every object with `per_object`). With `ordered` the rows are taken in
    the order given (a suite's: scene by scene, each by run)."""
    if not ordered:
        rows = sorted(rows, key=lambda r: r["run"])

    def pick(r: Mapping[str, Any]) -> List[Mapping[str, Any]]:
        return [t for t in r["transports"] if object is None or t["object"] == object]

    def per_run(f: Callable[[Mapping[str, Any]], float]) -> Estimate:
        values = []
        for r in rows:
            s = 0.0
            for t in pick(r):
                s += f(t)
            values.append(s)
        return _mean(values)

    transports = [t for r in rows for t in pick(r)]
    projected = [t for t in transports if t["projection_rollouts"] is not None]
    objects: Dict[str, Summary] = {}
    if per_object and object is None and rows:
        for t in rows[0]["transports"]:
            objects[t["object"]] = summarise(rows, t["object"], ordered=True)
    return Summary(
        success_rate=_proportion(sum(1 for t in transports if t["success"]), len(transports)),
        failures_per_run=per_run(lambda t: float(t["collision_failures"] + t["reachability_failures"])),
        collision_failures_per_run=per_run(lambda t: float(t["collision_failures"])),
        reachability_failures_per_run=per_run(lambda t: float(t["reachability_failures"])),
        all_failures_per_run=per_run(lambda t: float(t["all_failures"])),
        sim_runtime_per_run_s=per_run(lambda t: float(t["sim_time_s"])),
        projection_wall_ms_per_object=_mean([t["projection_wall_ms"] for t in projected]) if projected else None,
        rollouts_per_object=_mean([float(t["projection_rollouts"]) for t in projected]) if projected else None,
        fidelity=_fidelity(transports) if projected else None,
        per_object=objects,
    )


def pool_suite(
    scenes: Sequence[Tuple[Sequence[Mapping[str, Any]], Sequence[Mapping[str, Any]]]],
    feasible: Sequence[Sequence[str]],
    name: str = "pooled",
    file: str = "",
) -> SceneRow:
    """The row of `prospect suite` for scenes taken together, each given as
    `(rows without projection, rows with projection)` (one row per run, as a
    sweep writes them), in the suite's order, with the objects whose
    transports the feasibility oracle finds feasible in each
    (`_native.feasible_objects`): as `run_suite` computes it, every
    transport of every scene together (runs scene by scene, each in run
    order), with the same Rust statistics."""
    without = [r for w, _ in scenes for r in sorted(w, key=lambda r: r["run"])]
    with_ = [r for _, p in scenes for r in sorted(p, key=lambda r: r["run"])]
    projected = [
        t
        for (_, p), ok in zip(scenes, feasible)
        for r in sorted(p, key=lambda r: r["run"])
        for t in r["transports"]
        if t["projection_rollouts"] is not None and t["object"] in ok
    ]
    found = sum(1 for t in projected if t["projection_successful_rollouts"] > 0)
    walls = [float(t["projection_wall_ms"]) for r in with_ for t in r["transports"] if t["projection_rollouts"] is not None]
    from prospect import _native

    return SceneRow(
        name=name,
        file=file,
        transports=sum(len(min(w, key=lambda r: r["run"])["transports"]) for w, _ in scenes if w),
        without_projection=summarise(without, ordered=True, per_object=False),
        with_projection=summarise(with_, ordered=True, per_object=False),
        feasible_transports=sum(len(ok) for ok in feasible),
        projection_found_rate=_proportion(found, len(projected)),
        fidelity=_fidelity([t for r in with_ for t in r["transports"]]),
        projection_wall_ms_p50=_native.percentile(walls, 50.0),
        projection_wall_ms_p99=_native.percentile(walls, 99.0),
        failed_while_holding=sum(1 for r in without + with_ for t in r["transports"] if not t["success"] and t.get("held_at_start")),
    )


def _config_cell(config: Configuration, key: str) -> str:
    """The printed value of a configuration's `key`: the scene by its file
    name, `reproject` as metres/radians."""
    v = config.to_dict()[key]
    if key == "scene":
        return "breakfast" if v is None else Path(v).name
    if isinstance(v, list):
        return "/".join(f"{x:g}" for x in v)
    return "-" if v is None else f"{v:g}" if isinstance(v, float) else str(v)


def _config_brief(config: Configuration) -> str:
    """`key value` for every key with a value other than its default (`runs` always)."""
    d = config.to_dict()
    return ", ".join(f"{k} {_config_cell(config, k)}" for k in DEFAULTS if k == "runs" or d[k] != DEFAULTS[k])


@dataclass(frozen=True)
class ConfigurationResult:
    """The statistics of one configuration, as `prospect experiment` gives them."""

    config: Configuration
    without_projection: Summary
    with_projection: Summary

    def to_dict(self) -> Dict[str, Any]:
        return {
            "config": self.config.to_dict(),
            "without_projection": self.without_projection.to_dict(),
            "with_projection": self.with_projection.to_dict(),
        }

    def __repr__(self) -> str:
        """The configuration and its two ways of running side by side."""
        lines = [f"ConfigurationResult: {_config_brief(self.config)} (key {self.config.key}, 95% intervals)"]
        lines += _comparison([("without projection", self.without_projection), ("with projection", self.with_projection)])
        return "\n".join(lines)


@dataclass(frozen=True)
class SweepReport:
    """What a sweep did: the statistics per configuration, where its rows
    are, how many runs it ran now and how many it found already done."""

    configurations: List[ConfigurationResult]
    out: Optional[Path]
    runs: int
    resumed_runs: int
    wall_s: float
    backend: str
    rows: List[Dict[str, Any]] = field(repr=False, compare=False, default_factory=list)

    @property
    def runs_per_second(self) -> float:
        """Runs run now per second of wall time."""
        return self.runs / self.wall_s if self.wall_s > 0 else float("nan")

    def __repr__(self) -> str:
        """One row per configuration: the keys some configuration sets, the
        objects delivered and the failures per run without and with projection."""
        where = f"rows in {self.out}" if self.out is not None else "rows in .rows only"
        lines = [
            f"SweepReport: {len(self.configurations)} configurations, {self.runs} runs now + {self.resumed_runs} resumed, "
            f"{self.backend}, {self.wall_s:.1f} s wall ({self.runs_per_second:.1f} runs/s), {where}"
        ]
        dicts = [c.config.to_dict() for c in self.configurations]
        keys = [k for k in DEFAULTS if k in ("runs", "rollouts", "cost") or any(d[k] != DEFAULTS[k] for d in dicts)]
        rows = []
        for c in self.configurations:
            w, p = c.without_projection, c.with_projection
            rows.append(
                [_config_cell(c.config, k) for k in keys]
                + [
                    _ci(w.success_rate, 1, 100.0),
                    _ci(p.success_rate, 1, 100.0),
                    _ci(w.failures_per_run, 2),
                    _ci(p.failures_per_run, 2),
                    _ratio(w.failures_per_run.value, p.failures_per_run.value),
                ]
            )
        header = keys + ["delivered without [%]", "delivered with [%]", "failures per run without", "failures per run with", "ratio"]
        align = "".join("<" if k in ("scene", "cost") else ">" for k in keys) + ">>>>>"
        lines += _table(header, rows, align, "configurations (.configurations)")
        return "\n".join(lines)

    def suite(self) -> SuiteReport:
        """The configurations as one suite, pooled exactly as `prospect
        suite` pools its scenes (see `pool_suite`): a row per configuration
        (its scene's name and file) in the sweep's order, and the pooled
        row. The configurations must differ in their scene only."""
        if not self.configurations:
            raise ValueError("a suite needs at least one configuration")
        first = self.configurations[0].config
        for c in self.configurations:
            if replace(c.config, scene=first.scene) != first:
                raise ValueError(f"a suite's configurations differ in their scene only; {_config_brief(c.config)} differs from {_config_brief(first)}")
        per_scene = []
        for c in self.configurations:
            mine = [r for r in self.rows if r["config"] == c.config.key]
            per_scene.append(([r for r in mine if not r["projection"]], [r for r in mine if r["projection"]]))
        from prospect import _native

        feasible = [_native.feasible_objects(c.config.scene) for c in self.configurations]
        scenes = [
            pool_suite([runs], [ok], name=_scene(c.config.scene).name, file=c.config.scene or "")
            for c, runs, ok in zip(self.configurations, per_scene, feasible)
        ]
        return SuiteReport(runs=first.runs, seed=first.seed, scenes=scenes, pooled=pool_suite(per_scene, feasible))

    def to_dict(self) -> Dict[str, Any]:
        return {
            "configurations": [c.to_dict() for c in self.configurations],
            "out": None if self.out is None else str(self.out),
            "runs": self.runs,
            "resumed_runs": self.resumed_runs,
            "wall_s": self.wall_s,
            "backend": self.backend,
        }


# --- Parquet ---------------------------------------------------------------


def _parts_dir(out: Path) -> Path:
    return out.with_name(out.name + ".parts")


def _task_key(config: str, projection: bool, start: int) -> str:
    return f"{config}-{'with' if projection else 'without'}-{start}"


def _read_rows(path: Path) -> List[Dict[str, Any]]:
    import pyarrow.parquet as pq

    rows: List[Dict[str, Any]] = pq.read_table(path).to_pylist()
    return rows


def _write_rows(path: Path, rows: List[Dict[str, Any]]) -> None:
    """Writes `rows` to `path` atomically (a temporary file, then a rename)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    tmp = path.with_name(path.name + ".tmp")
    pq.write_table(pa.Table.from_pylist(rows, schema=_schema()), tmp)
    os.replace(tmp, path)


def _schema() -> Any:
    import pyarrow as pa

    transport = pa.struct(
        [
            ("object", pa.string()),
            ("success", pa.bool_()),
            ("failure", pa.string()),
            ("collision_failures", pa.int64()),
            ("reachability_failures", pa.int64()),
            ("all_failures", pa.int64()),
            ("sim_time_s", pa.float64()),
            ("arm", pa.string()),
            ("grasp", pa.string()),
            ("projection_rollouts", pa.int64()),
            ("projection_successful_rollouts", pa.int64()),
            ("projection_wall_ms", pa.float64()),
            ("held_at_start", pa.list_(pa.string())),
            ("fidelity_first_try_succeeded", pa.bool_()),
            ("fidelity_reality_failure", pa.string()),
            ("fidelity_foreseen", pa.bool_()),
        ]
    )
    return pa.schema(
        [
            ("config", pa.string()),
            ("config_scene", pa.string()),
            ("config_runs", pa.int64()),
            ("config_seed", pa.uint64()),
            ("config_rollouts", pa.int64()),
            ("config_max_rollouts", pa.int64()),
            ("config_cost", pa.string()),
            ("config_reproject", pa.list_(pa.float64())),
            ("config_pose_margin_m", pa.float64()),
            ("config_deadline", pa.float64()),
            ("config_threads", pa.int64()),
            ("run", pa.int64()),
            ("run_seed", pa.uint64()),
            ("projection", pa.bool_()),
            ("transports", pa.list_(transport)),
            ("delivered", pa.int64()),
            ("collision_failures", pa.int64()),
            ("reachability_failures", pa.int64()),
            ("all_failures", pa.int64()),
            ("sim_time_s", pa.float64()),
            ("wall_ms", pa.float64()),
        ]
    )


# --- running ---------------------------------------------------------------

_Task = Tuple[Configuration, bool, int, int]


def _tasks(configs: Sequence[Configuration], batch_size: int) -> List[_Task]:
    out = []
    for c in configs:
        for projection in (False, True):
            for start in range(0, c.runs, batch_size):
                out.append((c, projection, start, min(start + batch_size, c.runs)))
    return out


def _ray_available() -> bool:
    try:
        import ray  # noqa: F401
    except ImportError:
        return False
    return True


def _run_ray(todo: List[_Task], on_done: Callable[[_Task, List[Dict[str, Any]]], None], max_retries: int) -> None:
    import ray

    if not ray.is_initialized():
        ray.init()
    remote = ray.remote(num_cpus=1, max_retries=max_retries)(_task)
    pending = {remote.remote(c.to_dict(), p, a, b, 1): (c, p, a, b) for c, p, a, b in todo}
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                task = pending.pop(ref)
                on_done(task, ray.get(ref))
    except BaseException:
        for ref in pending:
            ray.cancel(ref)
        raise


def _run_local(todo: List[_Task], on_done: Callable[[_Task, List[Dict[str, Any]]], None], workers: Optional[int]) -> None:
    workers = workers or os.cpu_count() or 1
    pool = concurrent.futures.ProcessPoolExecutor(max_workers=workers)
    try:
        futures = {pool.submit(_task, c.to_dict(), p, a, b, 1): (c, p, a, b) for c, p, a, b in todo}
        for f in concurrent.futures.as_completed(futures):
            on_done(futures[f], f.result())
    except BaseException:
        # Stop at once (Ctrl-C): queued tasks are dropped, finished ones are in the parts.
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def sweep(
    configs: Iterable[Union[Configuration, Mapping[str, Any]]],
    out: Union[None, str, "os.PathLike[str]"] = None,
    *,
    backend: str = "auto",
    batch_size: int = 50,
    workers: Optional[int] = None,
    max_retries: int = 3,
    progress: Optional[Callable[[int, int], None]] = None,
) -> SweepReport:
    """Runs every configuration (see the module docstring) as tasks of
    `batch_size` runs: on Ray (`backend="ray"`, each task retried up to
    `max_retries` times if its worker dies), on a local process pool of
    `workers` processes (`backend="local"`), or on Ray if it is installed
    (`"auto"`). Rows go to the Parquet file `out` (one per run; resumed if it
    exists); `progress(done_runs, total_runs)` is called as tasks finish.
    The statistics per configuration are those of `prospect.experiment`.
    """
    configurations = [Configuration.of(c) for c in configs]
    if not configurations:
        raise ValueError("a sweep needs at least one configuration")
    keys = [c.key for c in configurations]
    if len(set(keys)) != len(keys):
        raise ValueError("a sweep lists the same configuration twice")
    if batch_size < 1:
        raise ValueError("batch_size must be at least 1")
    if backend == "auto":
        backend = "ray" if _ray_available() else "local"
    if backend not in ("ray", "local"):
        raise ValueError(f'backend must be "ray", "local" or "auto", got {backend!r}')
    start_time = time.perf_counter()
    path = None if out is None else Path(out)
    rows: Dict[str, List[Dict[str, Any]]] = {}
    others: List[Dict[str, Any]] = []  # rows of configurations not in this sweep: kept in `out`
    if path is not None:
        parts = _parts_dir(path)
        found: List[Dict[str, Any]] = []
        if path.exists():
            found += _read_rows(path)
        if parts.is_dir():
            for p in sorted(parts.glob("*.parquet")):
                found += _read_rows(p)
        by_task: Dict[str, List[Dict[str, Any]]] = {}
        sizes = {c.key: c for c in configurations}
        for r in found:
            c = sizes.get(r["config"])
            if c is None:
                others.append(r)
                continue
            start = (r["run"] // batch_size) * batch_size
            by_task.setdefault(_task_key(r["config"], r["projection"], start), []).append(r)
        for k, rs in by_task.items():
            # Deduplicate (a part may repeat rows merged into `out` already).
            unique = {(r["run"], r["projection"]): r for r in rs}
            rows[k] = sorted(unique.values(), key=lambda r: r["run"])
    all_tasks = _tasks(configurations, batch_size)
    todo = [t for t in all_tasks if len(rows.get(_task_key(t[0].key, t[1], t[2]), [])) != t[3] - t[2]]
    resumed = sum(t[3] - t[2] for t in all_tasks) - sum(t[3] - t[2] for t in todo)
    total = sum(t[3] - t[2] for t in all_tasks)
    done_runs = resumed

    def on_done(task: _Task, result: List[Dict[str, Any]]) -> None:
        nonlocal done_runs
        c, projection, a, _ = task
        key = _task_key(c.key, projection, a)
        rows[key] = result
        if path is not None:
            parts = _parts_dir(path)
            parts.mkdir(parents=True, exist_ok=True)
            _write_rows(parts / f"{key}.parquet", result)
        done_runs += len(result)
        if progress is not None:
            progress(done_runs, total)

    if todo:
        if backend == "ray":
            _run_ray(todo, on_done, max_retries)
        else:
            _run_local(todo, on_done, workers)
    all_rows = [r for t in all_tasks for r in rows[_task_key(t[0].key, t[1], t[2])]]
    if path is not None:
        _write_rows(path, others + all_rows)
        parts = _parts_dir(path)
        if parts.is_dir():
            for p in parts.glob("*.parquet"):
                p.unlink()
            parts.rmdir()
    results = []
    for c in configurations:
        mine = [r for r in all_rows if r["config"] == c.key]
        results.append(
            ConfigurationResult(
                config=c,
                without_projection=summarise([r for r in mine if not r["projection"]]),
                with_projection=summarise([r for r in mine if r["projection"]]),
            )
        )
    return SweepReport(
        configurations=results,
        out=path,
        runs=total - resumed,
        resumed_runs=resumed,
        wall_s=time.perf_counter() - start_time,
        backend=backend,
        rows=all_rows,
    )

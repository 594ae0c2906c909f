"""The results of `prospect.run`, `prospect.project`, `prospect.experiment`
and `prospect.suite` as plain Python objects.

Every result is a dataclass with plain attributes (numbers, strings, lists,
dicts, other results); task trees are `prospect.TaskTree`s. `to_dict()`
gives the JSON form, with the same keys as the CLI's `--json` output
(`prospect run --json`, `prospect project --json`, `prospect experiment
--json`, `prospect suite --json`), so `json.dumps(result.to_dict())` is what the CLI would print.

The results that hold others (an experiment report, a projection record, a
scenario run, a summary) print as short tables, in `repr()` (a REPL's or a
notebook's echo) and `str()` alike; their attributes hold everything.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

from prospect._native import TaskTree

__all__ = [
    "Estimate",
    "ExperimentReport",
    "FidelitySummary",
    "Parameters",
    "ProjectionRecord",
    "ProjectionSummary",
    "Rollout",
    "ScenarioRun",
    "SceneRow",
    "SuiteReport",
    "Summary",
    "TransportResult",
]

# Field metadata: "json": False leaves a field out of to_dict (task trees,
# records the CLI does not print); "omit": "none" / "empty" leaves it out when
# it is None / empty, as the Rust serialisation does.

# --- printing: the summary tables ---------------------------------------------

#: The most rows a summary table prints; the rest are counted ("... 12 more").
MAX_ROWS = 20
#: The widest a text cell (a failure message) is printed.
MAX_CELL = 40


def _cell(text: str) -> str:
    return text if len(text) <= MAX_CELL else text[: MAX_CELL - 3] + "..."


def _table(header: Sequence[str], rows: Sequence[Sequence[str]], align: str = "", what: str = "") -> List[str]:
    """The lines of a table, indented, each column as wide as its widest
    cell: aligned by `align` ("<" left, ">" right per column; by default the
    first column left and the others right). Rows after `MAX_ROWS` are
    counted in a last line "... N more `what`"."""
    shown = list(rows[:MAX_ROWS])
    widths = [max(len(r[i]) for r in [header, *shown]) for i in range(len(header))]
    lines = []
    for r in [header, *shown]:
        cells = []
        for i, (c, w) in enumerate(zip(r, widths)):
            a = align[i] if i < len(align) else ("<" if i == 0 else ">")
            cells.append(c.ljust(w) if a == "<" else c.rjust(w))
        lines.append(("  " + "  ".join(cells)).rstrip())
    if len(rows) > len(shown):
        lines.append(f"  ... {len(rows) - len(shown)} more {what}".rstrip())
    return lines


def _ci(e: Optional["Estimate"], digits: int, scale: float = 1.0) -> str:
    """`value [low, high]`, or "-" for no estimate."""
    if e is None:
        return "-"
    return f"{e.value * scale:.{digits}f} [{e.ci_low * scale:.{digits}f}, {e.ci_high * scale:.{digits}f}]"


def _ratio(without: float, other: float) -> str:
    """How many times fewer (or more) failures `other` has than `without`."""
    if without == 0.0 and other == 0.0:
        return "-"
    if other == 0.0:
        return "none with"
    if without == 0.0:
        return "none without"
    if without >= other:
        return f"{without / other:.1f}x fewer"
    return f"{other / without:.1f}x more"


def _comparison(ways: Sequence[Tuple[str, "Summary"]]) -> List[str]:
    """The lines of a table comparing ways of running (as `prospect
    experiment`'s Figure 7): a column per way, each after the first with
    its ratio of failures to the first."""
    header = [""]
    for i, (name, _) in enumerate(ways):
        header += [name] if i == 0 else [name, "ratio"]

    def row(label: str, cell: Callable[["Summary"], str], failures: Optional[Callable[["Summary"], float]] = None) -> List[str]:
        first = ways[0][1]
        out = [label, cell(first)]
        for _, s in ways[1:]:
            out += [cell(s), _ratio(failures(first), failures(s)) if failures is not None else ""]
        return out

    rows = [
        row("runs", lambda s: str(s.failures_per_run.n)),
        row("delivered [%]", lambda s: _ci(s.success_rate, 1, 100.0)),
        row("failures per run", lambda s: _ci(s.failures_per_run, 2), lambda s: s.failures_per_run.value),
        row("  collision", lambda s: _ci(s.collision_failures_per_run, 2), lambda s: s.collision_failures_per_run.value),
        row("  reachability", lambda s: _ci(s.reachability_failures_per_run, 2), lambda s: s.reachability_failures_per_run.value),
        row("runtime per run [s]", lambda s: _ci(s.sim_runtime_per_run_s, 1)),
    ]
    if any(s.projection_wall_ms_per_object is not None for _, s in ways):
        rows.append(row("projection per object [ms]", lambda s: _ci(s.projection_wall_ms_per_object, 1)))
        rows.append(row("rollouts per object", lambda s: _ci(s.rollouts_per_object, 1)))
    return _table(header, rows)


def _plain(value: Any) -> Any:
    if isinstance(value, _Result):
        return value.to_dict()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


class _Result:
    """The shared `to_dict` of the result dataclasses."""

    def to_dict(self) -> Dict[str, Any]:
        """The JSON form, with the CLI's `--json` keys."""
        out: Dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            if not f.metadata.get("json", True):
                continue
            v = getattr(self, f.name)
            omit = f.metadata.get("omit")
            if (omit == "none" and v is None) or (omit == "empty" and not v):
                continue
            out[f.name] = _plain(v)
        return out


@dataclass(frozen=True)
class Estimate(_Result):
    """A mean or a rate with its 95% confidence interval, from `n` samples."""

    value: float
    ci_low: float
    ci_high: float
    n: int

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Estimate":
        return Estimate(float(d["value"]), float(d["ci_low"]), float(d["ci_high"]), int(d["n"]))


@dataclass(frozen=True)
class Parameters(_Result):
    """The parameters projection chooses: the paper's four, where the base
    stood to pick up (`{"position", "orientation"}`), the arm, the grasp and
    where the base stood to place, and where the object was placed (the
    requested target, or the nearby one delivering moved on to; `None` when
    the placing named no target pose). `grasp_turn` is where around a round
    object the grasp took it (radians about its vertical axis; 0 for
    others)."""

    pick_base: Dict[str, List[float]]
    arm: str
    grasp: str
    place_base: Dict[str, List[float]]
    place_target: Optional[Dict[str, List[float]]]
    grasp_turn: float = 0.0

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Parameters":
        return Parameters(
            dict(d["pick_base"]),
            d["arm"],
            d["grasp"],
            dict(d["place_base"]),
            None if d.get("place_target") is None else dict(d["place_target"]),
            float(d.get("grasp_turn", 0.0)),
        )


@dataclass(frozen=True)
class Rollout(_Result):
    """One rollout of a projection, with its task tree (`None` if it crashed)."""

    index: int
    seed: int
    success: bool
    parameters: Optional[Parameters]
    failures: int
    #: Why it was not chosen, if it did not succeed: the failure class it failed with
    #: (`"object-unfetchable"`), or the outcome's kebab-case name and why (`"cost-failed: ..."`,
    #: `"panicked: ..."`, `"not-run"`).
    outcome: Optional[str]
    cost: Optional[float]
    sim_time_s: float
    wall_ms: float
    #: When it started, in milliseconds after the projection started.
    wall_start_ms: float
    #: The index of the rayon thread that ran it, in its pool; `None` off any pool.
    wall_thread: Optional[int]
    tree: Optional[TaskTree] = field(default=None, metadata={"json": False}, compare=False)

    @staticmethod
    def from_native(d: Mapping[str, Any], tree: Optional[TaskTree]) -> "Rollout":
        p = d.get("parameters")
        return Rollout(
            index=d["index"],
            seed=d["seed"],
            success=d["success"],
            parameters=Parameters.from_dict(p) if p is not None else None,
            failures=d["failures"],
            outcome=d["outcome"],
            cost=d.get("cost"),
            sim_time_s=d["sim_time_s"],
            wall_ms=d["wall_ms"],
            wall_start_ms=d["wall_start_ms"],
            wall_thread=d.get("wall_thread"),
            tree=tree,
        )


@dataclass(frozen=True)
class ProjectionRecord(_Result):
    """What one projection did: every rollout, the chosen one (its index)."""

    object: str
    rollouts: List[Rollout]
    chosen: Optional[int]
    wall_ms: float
    cost_function: str

    @property
    def chosen_parameters(self) -> Optional[Parameters]:
        """The parameters of the chosen rollout, if any rollout succeeded."""
        if self.chosen is None:
            return None
        return self.rollouts[self.chosen].parameters

    def __repr__(self) -> str:
        """One line per rollout (the chosen one starred) and the choice."""
        ok = sum(r.success for r in self.rollouts)
        lines = [f"ProjectionRecord: {self.object}, {len(self.rollouts)} rollouts ({ok} succeeded), cost {self.cost_function}, {self.wall_ms:.1f} ms wall"]
        rows = []
        for r in self.rollouts:
            p = r.parameters
            rows.append(
                [
                    f"{r.index} *" if r.index == self.chosen else str(r.index),
                    "succeeded" if r.success else _cell(r.outcome or "failed"),
                    p.arm if p else "-",
                    p.grasp if p else "-",
                    str(r.failures),
                    "-" if r.cost is None else f"{r.cost:.2f}",
                    f"{r.wall_ms:.1f}",
                ]
            )
        lines += _table(["rollout", "outcome", "arm", "grasp", "failures", "cost", "wall [ms]"], rows, "<<<<>>>", "rollouts (.rollouts)")
        p = self.chosen_parameters
        if self.chosen is None:
            lines.append("  chosen: none, no rollout succeeded")
        else:
            cost = self.rollouts[self.chosen].cost
            what = f"{p.arm} arm, {p.grasp} grasp" if p else "no parameters"
            lines.append(f"  chosen: rollout {self.chosen}, {what}" + ("" if cost is None else f", cost {cost:.2f}"))
        return "\n".join(lines)

    @staticmethod
    def from_native(native: Tuple[Mapping[str, Any], Sequence[Tuple[Mapping[str, Any], Optional[TaskTree]]]]) -> "ProjectionRecord":
        d, rollouts = native
        return ProjectionRecord(
            object=d["object"],
            rollouts=[Rollout.from_native(r, t) for r, t in rollouts],
            chosen=d.get("chosen"),
            wall_ms=d["wall_ms"],
            cost_function=d["cost_function"],
        )


@dataclass(frozen=True)
class ProjectionSummary(_Result):
    """A projection in brief, as a transport reports it."""

    successful_rollouts: int
    rollouts: int
    wall_ms: float
    chosen: Optional[Tuple[str, str]]

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "ProjectionSummary":
        c = d.get("chosen")
        return ProjectionSummary(d["successful_rollouts"], d["rollouts"], d["wall_ms"], (c["arm"], c["grasp"]) if c else None)

    def to_dict(self) -> Dict[str, Any]:
        """The JSON form: `chosen` is `{"arm": ..., "grasp": ...}`, as in the CLI's `--json`."""
        out = super().to_dict()
        if self.chosen is not None:
            out["chosen"] = {"arm": self.chosen[0], "grasp": self.chosen[1]}
        return out


@dataclass(frozen=True)
class TransportResult(_Result):
    """How one transport went, judged by the ground truth."""

    object: str
    success: bool
    failure: Optional[str]
    collision_failures: int
    reachability_failures: int
    all_failures: int
    sim_time_s: float
    arm: Optional[str]
    grasp: Optional[str]
    projection: Optional[ProjectionSummary]
    #: The objects the robot held when this transport began (an earlier transport's, not put down).
    held_at_start: List[str] = field(default_factory=list)
    #: How reality's first try with the projected parameters went (`first_try_succeeded`,
    #: `reality_failure`, `foreseen`), if the transport was projected and projection chose.
    fidelity: Optional[Dict[str, Any]] = None

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "TransportResult":
        p = d.get("projection")
        return TransportResult(
            object=d["object"],
            success=d["success"],
            failure=d.get("failure"),
            collision_failures=d["collision_failures"],
            reachability_failures=d["reachability_failures"],
            all_failures=d["all_failures"],
            sim_time_s=d["sim_time_s"],
            arm=d.get("arm"),
            grasp=d.get("grasp"),
            projection=ProjectionSummary.from_dict(p) if p is not None else None,
            held_at_start=list(d.get("held_at_start", [])),
            fidelity=dict(d["fidelity"]) if d.get("fidelity") is not None else None,
        )


@dataclass(frozen=True)
class ScenarioRun(_Result):
    """One scenario run: every transport, its task tree and its projections.

    `to_dict()` is `prospect run --json` (with the tree's nodes under
    `task_tree`)."""

    seed: int
    projection: bool
    transports: List[TransportResult]
    sim_time_s: float
    wall_ms: float
    tree: TaskTree = field(metadata={"json": False}, compare=False)
    projections: List[ProjectionRecord] = field(default_factory=list, metadata={"json": False}, compare=False)

    def to_dict(self) -> Dict[str, Any]:
        out = super().to_dict()
        out["task_tree"] = self.tree.to_dict()["nodes"]
        return out

    def __repr__(self) -> str:
        """One line per transport, and where the tree and projections are."""
        ok = sum(t.success for t in self.transports)
        way = "with projection" if self.projection else "without projection"
        lines = [
            f"ScenarioRun: seed {self.seed}, {way}, {ok}/{len(self.transports)} delivered, "
            f"{self.sim_time_s:.1f} s simulated, {self.wall_ms:.1f} ms wall"
        ]
        rows = []
        for t in self.transports:
            p = t.projection
            rows.append(
                [
                    t.object,
                    "delivered" if t.success else _cell(t.failure or "failed"),
                    t.arm or "-",
                    t.grasp or "-",
                    str(t.collision_failures),
                    str(t.reachability_failures),
                    str(t.all_failures),
                    f"{t.sim_time_s:.1f}",
                    "-" if p is None else f"{p.successful_rollouts}/{p.rollouts}",
                ]
            )
        header = ["object", "outcome", "arm", "grasp", "collision", "reachability", "all failures", "sim [s]", "rollouts ok"]
        lines += _table(header, rows, "<<<<>>>>>", "transports (.transports)")
        lines.append(f"  .tree: {self.tree!r}; .projections: {len(self.projections)} records")
        return "\n".join(lines)

    @staticmethod
    def from_native(native: Tuple[Mapping[str, Any], TaskTree, Sequence[Any]]) -> "ScenarioRun":
        d, tree, projections = native
        return ScenarioRun(
            seed=d["seed"],
            projection=d["projection"],
            transports=[TransportResult.from_dict(t) for t in d["transports"]],
            sim_time_s=d["sim_time_s"],
            wall_ms=d["wall_ms"],
            tree=tree,
            projections=[ProjectionRecord.from_native(p) for p in projections],
        )


@dataclass(frozen=True)
class FidelitySummary(_Result):
    """The fidelity of projection over many projected transports: how often
    reality's first try with the projected parameters succeeded, and for the
    others the failure classes reality raised that the chosen rollout had
    not (`unforeseen`, by class name) or had (`foreseen`)."""

    transports: int
    first_try_success_rate: Estimate
    unforeseen: Dict[str, int]
    foreseen: int

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "FidelitySummary":
        return FidelitySummary(
            transports=int(d["transports"]),
            first_try_success_rate=Estimate.from_dict(d["first_try_success_rate"]),
            unforeseen={str(k): int(v) for k, v in d["unforeseen"].items()},
            foreseen=int(d["foreseen"]),
        )


@dataclass(frozen=True)
class Summary(_Result):
    """Per-run averages of one way of running, with 95% confidence intervals."""

    success_rate: Estimate
    failures_per_run: Estimate
    collision_failures_per_run: Estimate
    reachability_failures_per_run: Estimate
    all_failures_per_run: Estimate
    sim_runtime_per_run_s: Estimate
    projection_wall_ms_per_object: Optional[Estimate] = field(default=None, metadata={"omit": "none"})
    rollouts_per_object: Optional[Estimate] = field(default=None, metadata={"omit": "none"})
    #: With projection: the fidelity of its projected transports.
    fidelity: Optional[FidelitySummary] = field(default=None, metadata={"omit": "none"})
    per_object: Dict[str, "Summary"] = field(default_factory=dict, metadata={"omit": "empty"})

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Summary":
        def est(key: str) -> Optional[Estimate]:
            v = d.get(key)
            return Estimate.from_dict(v) if v is not None else None

        return Summary(
            success_rate=Estimate.from_dict(d["success_rate"]),
            failures_per_run=Estimate.from_dict(d["failures_per_run"]),
            collision_failures_per_run=Estimate.from_dict(d["collision_failures_per_run"]),
            reachability_failures_per_run=Estimate.from_dict(d["reachability_failures_per_run"]),
            all_failures_per_run=Estimate.from_dict(d["all_failures_per_run"]),
            sim_runtime_per_run_s=Estimate.from_dict(d["sim_runtime_per_run_s"]),
            projection_wall_ms_per_object=est("projection_wall_ms_per_object"),
            rollouts_per_object=est("rollouts_per_object"),
            fidelity=FidelitySummary.from_dict(d["fidelity"]) if d.get("fidelity") is not None else None,
            per_object={k: Summary.from_dict(v) for k, v in d.get("per_object", {}).items()},
        )

    def __repr__(self) -> str:
        """One row for all objects and one per object, with intervals."""
        lines = [f"Summary: {self.failures_per_run.n} runs, {self.success_rate.n} transports (95% intervals)"]
        rows = []
        for name, s in [("all", self), *self.per_object.items()]:
            rows.append(
                [
                    name,
                    _ci(s.success_rate, 1, 100.0),
                    _ci(s.failures_per_run, 2),
                    _ci(s.collision_failures_per_run, 2),
                    _ci(s.reachability_failures_per_run, 2),
                    _ci(s.sim_runtime_per_run_s, 1),
                ]
            )
        header = ["object", "delivered [%]", "failures per run", "collision", "reachability", "runtime per run [s]"]
        lines += _table(header, rows, what="objects (.per_object)")
        if self.projection_wall_ms_per_object is not None:
            lines.append(
                f"  projection per object: {_ci(self.projection_wall_ms_per_object, 1)} ms, "
                f"{_ci(self.rollouts_per_object, 1)} rollouts"
            )
        return "\n".join(lines)


@dataclass(frozen=True)
class ExperimentReport(_Result):
    """The breakfast experiment: N paired runs without and with projection.

    `to_dict()` is `prospect experiment --json` (without the two first runs,
    which are attributes here)."""

    runs: int
    seed: int
    rollouts: int
    cost: str
    without_projection: Summary
    with_projection: Summary
    wall_s: float
    first_without: ScenarioRun = field(metadata={"json": False}, compare=False)
    first_with: ScenarioRun = field(metadata={"json": False}, compare=False)
    #: With `reproject`: the third way, projection with the re-projection policy.
    with_reprojection: Optional[Summary] = field(default=None, metadata={"omit": "none"})
    #: Its thresholds (metres, radians).
    reprojection_thresholds: Optional[Tuple[float, float]] = field(default=None, metadata={"omit": "none"})

    @staticmethod
    def from_native(native: Tuple[Mapping[str, Any], Any, Any]) -> "ExperimentReport":
        d, first_without, first_with = native
        return ExperimentReport.from_dict(d, ScenarioRun.from_native(first_without), ScenarioRun.from_native(first_with))

    @staticmethod
    def from_dict(d: Mapping[str, Any], first_without: "ScenarioRun", first_with: "ScenarioRun") -> "ExperimentReport":
        """The report of the experiment's JSON `d` (the keys of `prospect
        experiment --json`), with the first run of each way."""
        return ExperimentReport(
            runs=d["runs"],
            seed=d["seed"],
            rollouts=d["rollouts"],
            cost=d["cost"],
            without_projection=Summary.from_dict(d["without_projection"]),
            with_projection=Summary.from_dict(d["with_projection"]),
            wall_s=d["wall_s"],
            first_without=first_without,
            first_with=first_with,
            with_reprojection=Summary.from_dict(d["with_reprojection"]) if d.get("with_reprojection") else None,
            reprojection_thresholds=tuple(d["reprojection_thresholds"]) if d.get("reprojection_thresholds") else None,  # type: ignore[arg-type]
        )

    def __repr__(self) -> str:
        """The ways of running side by side, as `prospect experiment`'s Figure 7."""
        ways = [("without projection", self.without_projection), ("with projection", self.with_projection)]
        if self.with_reprojection is not None:
            metres = f" (> {self.reprojection_thresholds[0]:g} m)" if self.reprojection_thresholds else ""
            ways.append((f"with re-projection{metres}", self.with_reprojection))
        lines = [
            f"ExperimentReport: {self.runs} runs each way, seed {self.seed}, {self.rollouts} rollouts per batch, "
            f"cost {self.cost}, {self.wall_s:.1f} s wall (95% intervals)"
        ]
        lines += _comparison(ways)
        lines.append("  per object: .without_projection, .with_projection; the first runs: .first_without, .first_with")
        return "\n".join(lines)


def _opt_ms(x: Optional[float]) -> str:
    return "-" if x is None else f"{x:.1f}"


@dataclass(frozen=True)
class SceneRow(_Result):
    """One scene of a suite (or, as `SuiteReport.pooled`, every scene
    together): the runs without and with projection, the transports the
    feasibility oracle calls feasible (None when it was not asked),
    projection's found rate, its fidelity, its wall time per projected
    transport (median and 99th percentile, ms), and the transports that
    began while an earlier object was still held and failed."""

    name: str
    file: str
    transports: int
    without_projection: Summary
    with_projection: Summary
    feasible_transports: Optional[int]
    projection_found_rate: Estimate
    fidelity: FidelitySummary
    projection_wall_ms_p50: Optional[float]
    projection_wall_ms_p99: Optional[float]
    failed_while_holding: int

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "SceneRow":
        return SceneRow(
            name=d["name"],
            file=str(d["file"]),
            transports=int(d["transports"]),
            without_projection=Summary.from_dict(d["without_projection"]),
            with_projection=Summary.from_dict(d["with_projection"]),
            feasible_transports=d.get("feasible_transports"),
            projection_found_rate=Estimate.from_dict(d["projection_found_rate"]),
            fidelity=FidelitySummary.from_dict(d["fidelity"]),
            projection_wall_ms_p50=d.get("projection_wall_ms_p50"),
            projection_wall_ms_p99=d.get("projection_wall_ms_p99"),
            failed_while_holding=int(d["failed_while_holding"]),
        )


@dataclass(frozen=True)
class SuiteReport(_Result):
    """The experiment on every scene of a suite: a row per scene, in the
    order given, and the pooled row over all of them (95% intervals).

    `to_dict()` is `prospect suite --json`."""

    runs: int
    seed: int
    scenes: List[SceneRow]
    pooled: SceneRow

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "SuiteReport":
        return SuiteReport(
            runs=int(d["runs"]),
            seed=int(d["seed"]),
            scenes=[SceneRow.from_dict(r) for r in d["scenes"]],
            pooled=SceneRow.from_dict(d["pooled"]),
        )

    def __repr__(self) -> str:
        """The pooled row, then a row per scene, as `prospect suite` prints them."""
        lines = [f"SuiteReport: {len(self.scenes)} scenes, {self.runs} runs each way per scene, seed {self.seed} (95% intervals)"]
        rows = []
        for r in [self.pooled, *self.scenes]:
            rows.append(
                [
                    r.name,
                    str(r.transports),
                    "-" if r.feasible_transports is None else str(r.feasible_transports),
                    _ci(r.without_projection.success_rate, 1, 100.0),
                    _ci(r.with_projection.success_rate, 1, 100.0),
                    _ci(r.without_projection.failures_per_run, 2),
                    _ci(r.with_projection.failures_per_run, 2),
                    _ci(r.projection_found_rate, 1, 100.0),
                    _ci(r.fidelity.first_try_success_rate, 1, 100.0),
                    _opt_ms(r.projection_wall_ms_p50),
                    _opt_ms(r.projection_wall_ms_p99),
                ]
            )
        header = [
            "scene",
            "transports",
            "feasible",
            "delivered without [%]",
            "delivered with [%]",
            "failures/run without",
            "failures/run with",
            "found [%]",
            "fidelity [%]",
            "proj. ms p50",
            "p99",
        ]
        lines += _table(header, rows, what="scenes (.scenes)")
        return "\n".join(lines)

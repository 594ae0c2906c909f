"""Writes the headline section of BENCHMARKS.md: prospect's own figures.

Runs the release CLI's `prospect experiment --json` once and `prospect bench
--json` a few times (each figure the median over the runs; every bench
figure is itself a median of repeated measurements), and writes the section
with the machine (CPU model, cores, load), the date and the commit. Standard
library only: no virtualenv needed. `scripts/benchmarks` builds the CLI and
calls this; `--help` lists the options.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Optional

sys.path.insert(0, str(Path(__file__).resolve().parent))
import sections  # noqa: E402

REPO = Path(__file__).resolve().parents[1]

# The paper's figures (Kazhoyan and Beetz, the breakfast experiment, 10 runs
# each way): success rate and collision + reachability failures per run.
PAPER = {
    "success_without": 0.91,
    "success_with": 0.96,
    "failures_without": 55.45,
    "failures_with": 9.82,
    "projection_s_per_object": 6.2,
}


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    import platform

    return platform.processor() or platform.machine()


def load_average() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "?"


def git(*args: str) -> str:
    r = subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True)
    return r.stdout.strip() if r.returncode == 0 else ""


def commit() -> str:
    head = git("rev-parse", "--short=12", "HEAD") or "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return f"`{head}`" + (" (with uncommitted changes in the working tree)" if dirty else "")


def run_json(cmd: list[str]) -> tuple[dict[str, Any], float]:
    print("$", " ".join(cmd), file=sys.stderr, flush=True)
    t0 = time.monotonic()
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    return json.loads(out), time.monotonic() - t0


def num(x: Any) -> Optional[float]:
    return float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else None


def est(e: Any) -> tuple[Optional[float], Optional[float], Optional[float]]:
    """An estimate of the experiment's JSON: (value, ci_low, ci_high)."""
    if isinstance(e, dict):
        return num(e.get("value")), num(e.get("ci_low")), num(e.get("ci_high"))
    return num(e), None, None


def fmt(v: Optional[float], digits: int) -> str:
    return "–" if v is None else f"{v:,.{digits}f}"


def fmt_est(e: Any, digits: int, scale: float = 1.0, unit: str = "") -> str:
    v, lo, hi = est(e)
    if v is None:
        return "–"
    s = f"{fmt(v * scale, digits)}{unit}"
    if lo is not None and hi is not None:
        s += f" [{fmt(lo * scale, digits)}, {fmt(hi * scale, digits)}]"
    return s


def median_runs(runs: list[dict[str, Any]], key: str) -> tuple[Optional[float], Optional[float], Optional[float]]:
    """The median of `key` over the bench runs, and its smallest and largest value."""
    vals = [v for v in (num(r.get(key)) for r in runs) if v is not None]
    if not vals:
        return None, None, None
    return statistics.median(vals), min(vals), max(vals)


def experiment_section(exp: dict[str, Any], wall_s: float, cmd: str) -> list[str]:
    wo, wi = exp.get("without_projection", {}), exp.get("with_projection", {})
    w = []
    w.append("### The breakfast experiment\n")
    w.append(f"`{cmd}`: {exp.get('runs')} scenario runs each way on the same seeds, "
             f"{exp.get('rollouts')} rollouts per projection batch, cost `{exp.get('cost')}`; "
             "95% confidence intervals in brackets. Without projection is CRAM's default "
             "(costmap sampling, a random valid arm and grasp, CRAM's retries). "
             f"Wall time of the whole experiment: {wall_s:.1f} s.\n")
    w.append("| per run | without projection | with projection | the paper: without / with |")
    w.append("|---|---:|---:|---:|")
    w.append(f"| objects delivered | {fmt_est(wo.get('success_rate'), 1, 100, '%')} | "
             f"{fmt_est(wi.get('success_rate'), 1, 100, '%')} | "
             f"{PAPER['success_without']:.0%} / {PAPER['success_with']:.0%} |")
    w.append(f"| collision and reachability failures | {fmt_est(wo.get('failures_per_run'), 2)} | "
             f"{fmt_est(wi.get('failures_per_run'), 2)} | {PAPER['failures_without']} / {PAPER['failures_with']} |")
    w.append(f"| collision failures | {fmt_est(wo.get('collision_failures_per_run'), 2)} | "
             f"{fmt_est(wi.get('collision_failures_per_run'), 2)} | |")
    w.append(f"| reachability failures | {fmt_est(wo.get('reachability_failures_per_run'), 2)} | "
             f"{fmt_est(wi.get('reachability_failures_per_run'), 2)} | |")
    w.append(f"| every failure raised (perception and grasp slips included) | {fmt_est(wo.get('all_failures_per_run'), 2)} | "
             f"{fmt_est(wi.get('all_failures_per_run'), 2)} | |")
    w.append(f"| simulated execution time (s) | {fmt_est(wo.get('sim_runtime_per_run_s'), 1)} | "
             f"{fmt_est(wi.get('sim_runtime_per_run_s'), 1)} | |")
    w.append(f"| projection wall time per object (ms) | – | {fmt_est(wi.get('projection_wall_ms_per_object'), 2)} | "
             f"{PAPER['projection_s_per_object'] * 1000:,.0f} (with) |")
    w.append(f"| rollouts per object | – | {fmt_est(wi.get('rollouts_per_object'), 2)} | 4 (with) |")
    f_wo, f_wi = est(wo.get("failures_per_run"))[0], est(wi.get("failures_per_run"))[0]
    c_wo, c_wi = est(wo.get("collision_failures_per_run"))[0], est(wi.get("collision_failures_per_run"))[0]
    r_wo, r_wi = est(wo.get("reachability_failures_per_run"))[0], est(wi.get("reachability_failures_per_run"))[0]

    def ratio(a: Optional[float], b: Optional[float]) -> str:
        return f"{a / b:.1f}×" if a is not None and b else "–"

    w.append("")
    w.append(f"With projection, {ratio(f_wo, f_wi)} fewer collision and reachability failures per run "
             f"(collision {ratio(c_wo, c_wi)}, reachability {ratio(r_wo, r_wi)}); "
             f"the paper: {PAPER['failures_without'] / PAPER['failures_with']:.1f}×.\n")
    objects = sorted(set(wo.get("per_object", {})) | set(wi.get("per_object", {})))
    if objects:
        w.append("| object | delivered without | delivered with | failures per run without | with |")
        w.append("|---|---:|---:|---:|---:|")
        for o in objects:
            a, b = wo.get("per_object", {}).get(o, {}), wi.get("per_object", {}).get(o, {})
            w.append(f"| {o} | {fmt_est(a.get('success_rate'), 1, 100, '%')} | {fmt_est(b.get('success_rate'), 1, 100, '%')} | "
                     f"{fmt_est(a.get('failures_per_run'), 2)} | {fmt_est(b.get('failures_per_run'), 2)} |")
        w.append("")
    return w


# (figure, bench key, unit, digits): the rows of the speed table.
SPEED_ROWS = [
    ("tool-frame FK, PR2 right arm (7 joints)", "fk_tool_us", "µs", 3),
    ("FK and the 6×7 Jacobian", "jacobian_us", "µs", 3),
    ("IK solved, seeded reachable targets", "ik_success_rate", "%", 1),
    ("IK median", "ik_median_us", "µs", 2),
    ("IK mean", "ik_mean_us", "µs", 2),
    ("IK 99th percentile", "ik_p99_us", "µs", 1),
    ("collision check of the robot against the 12-box kitchen, FK included", "collision_us", "µs", 3),
    ("collision check against the whole breakfast scene (kitchen, objects, itself)", "collision_scene_us", "µs", 3),
    ("world fork (breakfast scene)", "fork_us", "µs", 3),
    ("transport rollout (fetch and deliver with their retries), median, one thread", "rollout_median_ms", "ms", 3),
    ("transport rollout, mean", "rollout_mean_ms", "ms", 3),
    ("projection of 4 rollouts on every core, median wall time", "projected_task_tree_4_wall_ms", "ms", 3),
    ("parallel efficiency of that projection, warm", "parallel_efficiency", "", 3),
    ("parallel efficiency, first projection after the helpers slept", "parallel_efficiency_cold_pool", "", 3),
    ("parallel efficiency with the rollouts' lengths known in hindsight", "parallel_efficiency_hindsight_order", "", 3),
    ("parallel efficiency of two threads of independent one-thread projections", "parallel_efficiency_independent_projections", "", 3),
    ("scenario run (five transports) without projection, wall time", "scenario_run_ms", "ms", 2),
    ("scenario run with projection, wall time", "scenario_run_projection_ms", "ms", 2),
]


def speed_section(runs: list[dict[str, Any]], cmd: str) -> list[str]:
    w = ["### Speed\n"]
    first = runs[0] if runs else {}
    w.append(f"`{cmd}`, {len(runs)} runs; a value is the median over the runs of the run's own "
             "median, the range its smallest and largest value. "
             f"{int(num(first.get('ik_targets')) or 0)} IK targets, seed {first.get('seed')}; "
             f"{first.get('parallel_cores_used', '?')} cores used by the parallel figures. "
             "The goals are `prospect bench`'s own; a goal missed is reported, not an error "
             "(docs/decisions/0004).\n")
    w.append("| figure | value | range over the runs | `--json` key | goal |")
    w.append("|---|---:|---:|---|---|")
    targets = first.get("targets", {}) if isinstance(first.get("targets"), dict) else {}
    for label, key, unit, digits in SPEED_ROWS:
        med, lo, hi = median_runs(runs, key)
        if med is None:
            continue
        scale = 100.0 if unit == "%" else 1.0
        u = "%" if unit == "%" else (f" {unit}" if unit else "")
        value = f"{fmt(med * scale, digits)}{u}"
        spread = f"{fmt(lo * scale, digits)}–{fmt(hi * scale, digits)}" if lo != hi else ""
        goal = ""
        if key in targets:
            t = targets[key]
            mets = [r.get("targets", {}).get(key, {}).get("met") for r in runs]
            goal = f"`{t.get('goal')}`: met in {sum(1 for m in mets if m)} of {len(mets)} runs"
        w.append(f"| {label} | {value} | {spread} | `{key}` | {goal} |")
    same = [r.get("parallel_same_outcomes") for r in runs]
    w.append("")
    w.append(f"Every projection on all cores had the outcomes of the one-thread projection: "
             f"{'yes' if all(s is True for s in same) else 'NO'} ({sum(1 for s in same if s is True)} of {len(same)} runs).\n")
    return w


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--prospect-cli", type=Path, required=True, help="the release `prospect` binary")
    ap.add_argument("--out", type=Path, default=REPO / "BENCHMARKS.md")
    ap.add_argument("--runs", type=int, default=1000, help="experiment runs each way (1000)")
    ap.add_argument("--bench-runs", type=int, default=3, help="runs of `prospect bench --json` (3)")
    ap.add_argument("--projections", type=int, default=20, help="`prospect bench --projections` (20)")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    cli = str(a.prospect_cli)

    started = datetime.datetime.now(datetime.timezone.utc)
    load_start = load_average()
    bench_args = ["bench", "--json", "--seed", str(a.seed), "--projections", str(a.projections)]
    bench_runs = [run_json([cli, *bench_args])[0] for _ in range(max(1, a.bench_runs))]
    exp_args = ["experiment", "--json", "--runs", str(a.runs), "--seed", str(a.seed)]
    exp, exp_wall = run_json([cli, *exp_args])
    load_end = load_average()
    took = (datetime.datetime.now(datetime.timezone.utc) - started).total_seconds()

    w = ["## prospect's own figures\n"]
    w.append(f"Written by `./scripts/benchmarks` on {started:%Y-%m-%d} (UTC) at commit {commit()}, "
             f"in {took:.0f} s, with the release CLI (`cargo build --release -p prospect-cli`).\n")
    w.append(f"- Machine: {cpu_model()}, {os.cpu_count()} logical cores; load average "
             f"{load_start} at the start, {load_end} at the end. Figures of a machine shared "
             "with other jobs move from run to run; ratios measured in one run move less.")
    w.append(f"- Commands: `prospect {' '.join(bench_args)}` ({len(bench_runs)} runs), "
             f"then `prospect {' '.join(exp_args)}`.\n")
    w += experiment_section(exp, exp_wall, "prospect " + " ".join(exp_args))
    w += speed_section(bench_runs, "prospect " + " ".join(bench_args))
    sections.replace_section(a.out, "headline", "\n".join(w))
    print(f"wrote the headline section of {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

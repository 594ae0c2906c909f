"""`python -m prospect.mujoco experiment [--scene F] [--runs N] [--seed S] [--json]`:
the breakfast experiment with MuJoCo as the reality, both ways (without
projection and with it) on the same seeds. `--json` prints the keys of
`prospect experiment --json` (plus, per way, `physics_failures`: the
failure classes physics raised, and `wall_s_per_run`). Bad input is one
line on stderr and exit code 2."""

from __future__ import annotations

import argparse
import json
import sys
from typing import List, Optional


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m prospect.mujoco",
        description="Execute prospect's plans in a MuJoCo physics reality.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    e = sub.add_parser(
        "experiment",
        help="N runs without projection and N with it, judged by physics",
        description="N scenario runs without projection and N with projection, on the same seeds "
        "as `prospect experiment`; each run's objects are judged delivered by physics (upright "
        "within 10 cm of the target after settling).",
    )
    e.add_argument("--scene", help="scene file (default: the built-in breakfast scene)")
    e.add_argument("--runs", type=int, default=1, help="runs each way (default 1)")
    e.add_argument("--seed", type=int, default=1, help="experiment seed (default 1)")
    e.add_argument("--json", action="store_true", help="print the report as JSON")
    args = parser.parse_args(argv)

    import prospect
    from prospect.mujoco.convert import ConversionError
    from prospect.mujoco.experiment import experiment, report_object

    if args.runs < 1:
        print(f"python -m prospect.mujoco: --runs must be at least 1, got {args.runs}", file=sys.stderr)
        return 2
    try:
        scene = prospect.Scene.breakfast() if args.scene is None else prospect.Scene.load(args.scene)
    except prospect.ProspectError as err:
        print(f"python -m prospect.mujoco: --scene {args.scene}: {err}", file=sys.stderr)
        return 2

    def progress(done: int, total: int) -> None:
        if sys.stderr.isatty():
            print(f"\r{done}/{total} runs", end="", file=sys.stderr, flush=True)

    try:
        report, _rows, first = experiment(scene, args.runs, seed=args.seed, progress=progress)
    except ConversionError as err:
        print(f"python -m prospect.mujoco: {err}", file=sys.stderr)
        return 2
    if sys.stderr.isatty():
        print(file=sys.stderr)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(repr(report_object(report, first)))
        for way in ("without_projection", "with_projection"):
            print(f"  {way}: physics failures {report[way]['physics_failures']}, "
                  f"{report[way]['wall_s_per_run']:.1f} s wall per run")
    return 0


if __name__ == "__main__":
    sys.exit(main())

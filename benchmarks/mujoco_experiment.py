"""The breakfast experiment with MuJoCo as the reality: N runs without
projection and N with it on the same seeds, judged by physics (docs/mujoco.md).
Prints success each way with its 95% interval, failures per run, the
fidelity of projection (the share of projected choices whose first try
worked in physics), the failure classes physics raised that projection had
not foreseen, and the wall time per run; `--json FILE` also writes the full
report and every run's row.

    python benchmarks/mujoco_experiment.py [--runs 100] [--seed 1] [--scene F] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any, Dict


def _ci(e: Dict[str, Any], scale: float = 1.0, digits: int = 2) -> str:
    return f"{e['value'] * scale:.{digits}f} [{e['ci_low'] * scale:.{digits}f}, {e['ci_high'] * scale:.{digits}f}]"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--scene")
    ap.add_argument("--json", dest="json_file")
    args = ap.parse_args()

    import prospect
    from prospect.mujoco.experiment import experiment

    scene = prospect.Scene.breakfast() if args.scene is None else prospect.Scene.load(args.scene)

    def progress(done: int, total: int) -> None:
        print(f"\r{done}/{total} runs", end="", file=sys.stderr, flush=True)

    report, rows, _first = experiment(scene, args.runs, seed=args.seed, progress=progress)
    print(file=sys.stderr)
    for way in ("without_projection", "with_projection"):
        s = report[way]
        print(f"{way}: delivered {_ci(s['success_rate'], 100, 1)} %, failures per run {_ci(s['failures_per_run'])}, "
              f"all failures per run {_ci(s['all_failures_per_run'])}, {s['wall_s_per_run']:.1f} s wall per run")
        print(f"  physics raised: {s['physics_failures']}")
        f = s.get("fidelity")
        if f:
            print(f"  fidelity: {_ci(f['first_try_success_rate'], 100, 1)} % of {f['transports']} projected choices "
                  f"worked in physics on the first try; unforeseen: {f['unforeseen']}, foreseen: {f['foreseen']}")
    if args.json_file:
        with open(args.json_file, "w") as out:
            json.dump({"report": report, "rows": rows}, out, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())

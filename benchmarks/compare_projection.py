"""Compares one projection of 4 rollouts on one thread between two builds of
the prospect CLI, per breakfast object: the median wall time of each, and
their ratio.

Each (seed, object) is projected by both binaries in turn, the order
alternating with the seed, with `RAYON_NUM_THREADS=1` and a single batch
(`prospect project --rollouts 4 --max-rollouts 4 --json`); the figure is the
projection's own `wall_ms`. Standard library only:

    python3 benchmarks/compare_projection.py OLD_CLI NEW_CLI [--seeds N]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess

OBJECTS = ["milk", "cup", "breakfast_cereal", "bowl", "spoon"]


def wall_ms(cli: str, obj: str, seed: int) -> float:
    """The wall time of one projection of `obj` by `cli` (milliseconds)."""
    out = subprocess.run(
        [cli, "project", "--object", obj, "--seed", str(seed), "--rollouts", "4",
         "--max-rollouts", "4", "--json"],
        capture_output=True, text=True, check=True,
        env=dict(os.environ, RAYON_NUM_THREADS="1"),
    ).stdout
    return float(json.loads(out)["wall_ms"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", help="the baseline CLI")
    parser.add_argument("new", help="the CLI compared with it")
    parser.add_argument("--seeds", type=int, default=200, help="projections per object and CLI")
    a = parser.parse_args()
    times = {o: {"old": [], "new": []} for o in OBJECTS}
    for seed in range(1, a.seeds + 1):
        for o in OBJECTS:
            order = [("old", a.old), ("new", a.new)]
            for which, cli in order if seed % 2 else reversed(order):
                times[o][which].append(wall_ms(cli, o, seed))
    ratios = []
    print(f"{'object':18} {'old median ms':>14} {'new median ms':>14} {'new/old':>8}")
    for o in OBJECTS:
        old, new = statistics.median(times[o]["old"]), statistics.median(times[o]["new"])
        ratios.append(new / old)
        print(f"{o:18} {old:14.3f} {new:14.3f} {new / old:8.3f}")
    print(f"per-object ratio: median {statistics.median(ratios):.3f}, largest {max(ratios):.3f}")


if __name__ == "__main__":
    main()

"""What Python adds to IK (issue 6): the cost of one `Robot.ik` call above
the Rust solve, `ik_batch`'s rate on one core and on all of them, and how
many cores `threads=` keeps busy.

    PROSPECT_ASSERT_SPEED=1 python -m pytest -s tests/python/test_ik_speed.py

The figures are printed; they are asserted only with PROSPECT_ASSERT_SPEED=1,
on a quiet machine (a shared, loaded one makes them meaningless)."""

from __future__ import annotations

import os
import time

import numpy as np
from conftest import PR2_TOML

import prospect

N = 1000


def best_of(n: int, f) -> float:  # type: ignore[no-untyped-def]
    best = float("inf")
    for _ in range(n):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def test_ik_overhead_and_batch_rate() -> None:
    robot = prospect.Robot.load(PR2_TOML)
    chain = robot.chain("right")
    rng = np.random.default_rng(0)
    lo = np.where(np.isfinite(chain.lower), chain.lower, -np.pi)
    hi = np.where(np.isfinite(chain.upper), chain.upper, np.pi)
    targets = chain.fk_batch(rng.uniform(lo, hi, size=(N, chain.dof)))
    park = chain.park

    one_core = best_of(5, lambda: robot.ik_batch(chain, targets, q0=park, threads=1))
    all_cores = best_of(5, lambda: robot.ik_batch(chain, targets, q0=park))

    # The overhead on a cheap solve (a few iterations), so that the solve's
    # own variation does not hide it: N single calls against the batch of
    # the same N targets on one thread.
    easy = np.repeat(chain.fk(park + 0.05)[None], N, axis=0)

    def singles() -> None:
        for t in easy:
            robot.ik(chain, t, q0=park)

    # Every core when asked: the CPU time of a batch on `cores` threads is
    # about `cores` times its wall time (the GIL is released; rayon inside).
    cores = os.cpu_count() or 1
    many = np.concatenate([targets] * 4)
    cpu, wall = time.process_time(), time.perf_counter()
    robot.ik_batch(chain, many, q0=park, threads=cores)
    busy = (time.process_time() - cpu) / (time.perf_counter() - wall)

    batch_easy = best_of(5, lambda: robot.ik_batch(chain, easy, q0=park, threads=1))
    single = best_of(5, singles)
    overhead_us = (single - batch_easy) / N * 1e6
    print(
        f"\nik_batch: {N / one_core:,.0f} solves/s on one core, {N / all_cores:,.0f} on all cores ({os.cpu_count()});"
        f" threads={cores} kept {busy:.2f} cores busy;"
        f" a single ik call takes {single / N * 1e6:.2f} us, {overhead_us:.2f} us above the Rust solve ({batch_easy / N * 1e6:.2f} us)"
    )
    if os.environ.get("PROSPECT_ASSERT_SPEED") == "1":
        assert overhead_us <= 2.0
        assert N / one_core >= 70_000
        assert busy >= 0.8 * cores


def test_ik_batch_releases_the_gil() -> None:
    """While ik_batch runs on another thread, this thread keeps running Python."""
    import threading

    robot = prospect.Robot.load(PR2_TOML)
    chain = robot.chain("right")
    far = chain.fk(chain.park)
    far[:3, 3] += 5.0  # unreachable: every solve uses its whole budget
    targets = np.repeat(far[None], 400, axis=0)
    done = threading.Event()

    def work() -> None:
        robot.ik_batch(chain, targets, threads=1)
        done.set()

    t = threading.Thread(target=work)
    ticks = 0
    t.start()
    while not done.is_set():
        ticks += 1
    t.join()
    assert ticks > 1000

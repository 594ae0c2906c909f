"""BENCHMARKS.md from the figures of one run of bench_peers.py (its
results.json): the machine, the command, the inputs, and the tables with
medians and the ratios peer / prospect (above 1: prospect is faster).

A row where prospect is behind says by how much, and the note says why:
the causes are in BEHIND, keyed by row; a row that falls behind without a
known cause says so instead of staying silent."""

from __future__ import annotations

import datetime
import math
from typing import Any, Optional

PYTHON_CALL = (
    "both figures are mostly the cost of one Python call into native code (argument conversion, the output array); "
    "the computation itself is compared in the native table"
)

# Why prospect is behind a peer on a row, when it is (keyed by row id).
BEHIND: dict[str, str] = {
    "fk_all/pinocchio": (
        "Pinocchio's call fills its preallocated `data.oMf` and returns nothing, while prospect's `Robot.fk` returns a "
        "new dict of every link's pose as a new 4x4 numpy array; with the same output, see the next row, and with a preallocated buffer as Pinocchio, the `Robot.fk_into` row"
    ),
    "fk_tool/pinocchio": PYTHON_CALL,
    "jacobian/pinocchio": PYTHON_CALL,
    "nfk_all": (
        "prospect's figure is through Python (`prospect bench` has no all-links figure): a Python call that builds a "
        "dict of numpy arrays, against Pinocchio in C++ filling `data.oMf`"
    ),
}

PIN_FORK = (
    "Pinocchio has no world to fork: its mutable state is `Data` (+ `GeometryData`), and a copy of `Data` copies every "
    "algorithm's buffers (dynamics and second-order derivative tensors included); a planner on Pinocchio would rather keep "
    "one `Data` per thread and copy only q, which is not a fork of a world with objects and attachments"
)

# Context a row always shows, ahead or behind.
ROW_NOTES: dict[tuple[str, str], str] = {
    ("fork", "pinocchio + coal"): PIN_FORK,
    ("fork", "pinocchio, kinematics only"): PIN_FORK,
    ("fork", "pybullet"): "pybullet's one way to keep and return to a state",
    ("fk_tool", "pinocchio"): PYTHON_CALL,
    ("jacobian", "pinocchio"): PYTHON_CALL,
}

PY_ROWS = [
    ("fk_tool", "FK of the tool frame (right arm, 7 joints)", ["pinocchio", "pybullet"]),
    ("fk_all", "FK of all links (whole robot)", ["pinocchio", "pinocchio, as numpy", "pybullet"]),
    ("fk_all_into", "FK of all links into a preallocated buffer", ["pinocchio"]),
    ("jacobian", "Jacobian of the right arm (6x7)", ["pinocchio", "pybullet"]),
    ("fork", "world fork", ["pinocchio + coal", "pinocchio, kinematics only", "pybullet"]),
]

PEER_API = {
    ("fk_tool", "pinocchio"): "`forwardKinematics` + `updateFramePlacement` on the reduced arm model",
    ("fk_tool", "pybullet"): "`resetJointStatesMultiDof` + `getLinkState(computeForwardKinematics=1)` on the arm body",
    ("fk_all", "pinocchio"): "`framesForwardKinematics` (every frame into `data.oMf`)",
    ("fk_all", "pinocchio, as numpy"): "`framesForwardKinematics`, then `{name: data.oMf[id].homogeneous}` (prospect's output)",
    ("fk_all", "pybullet"): "`resetJointStatesMultiDof` + `getLinkStates(computeForwardKinematics=1)`",
    ("fk_all_into", "pinocchio"): "`framesForwardKinematics` (every frame into its own `data.oMf`)",
    ("jacobian", "pinocchio"): "`computeFrameJacobian(..., LOCAL_WORLD_ALIGNED)` on the reduced arm",
    ("jacobian", "pybullet"): "`calculateJacobian`",
    ("fork", "pinocchio + coal"): "`data.copy()` + `geometry_data.copy()` (Pinocchio's mutable state)",
    ("fork", "pinocchio, kinematics only"): "`data.copy()` (no collision state)",
    ("fork", "pybullet"): "`saveState()` (in-memory snapshot; `removeState` in the same call, as prospect's fork is dropped)",
}

PROSPECT_API = {
    "fk_tool": "`Chain.fk`",
    "fk_all": "`Robot.fk` (dict of numpy arrays)",
    "fk_all_into": "`Robot.fk_into` (one (links, 4, 4) array)",
    "jacobian": "`Chain.jacobian`",
    "fork": "`World.fork`",
}


def us(v: Optional[float]) -> str:
    if v is None or not math.isfinite(v):
        return "–"
    if v >= 1000:
        return f"{v:,.0f}"
    if v >= 10:
        return f"{v:.1f}"
    if v >= 1:
        return f"{v:.2f}"
    return f"{v:.3f}"


def ratio(peer: Optional[float], ours: Optional[float]) -> tuple[str, Optional[float]]:
    if peer is None or ours is None or not (math.isfinite(peer) and math.isfinite(ours)) or ours <= 0:
        return "–", None
    r = peer / ours
    if r >= 1.1:
        return f"**{r:.1f}×**", r
    if r >= 1:
        return f"**{r:.2f}×**", r
    return f"{r:.2f}× (behind: {1 / r:.2f}× slower)", r


def note(key: str, r: Optional[float], extra: str = "") -> str:
    if r is None or r >= 1:
        return extra
    why = BEHIND.get(key, "cause not analysed yet")
    behind = f"prospect behind by {1 / r:.2f}×: {why}"
    return behind if why == extra else (extra + "; " if extra else "") + behind


def render(rep: dict[str, Any]) -> str:
    m, v = rep["machine"], rep["versions"]
    args = rep["args"]
    out: list[str] = []
    w = out.append
    w("# prospect beside Pinocchio, coal, python-fcl and pybullet\n")
    w(f"Generated by `{args['command']}` on {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC "
      f"at commit `{rep.get('commit', '?')}` ({rep['wall_s']:.0f} s); the script writes this section, do not edit it by hand. Its figures are medians; "
      "a ratio is peer time / prospect time, so above 1 prospect is faster.\n")
    w("## Machine\n")
    w(f"- CPU: {m['cpu']}, {m['cores']} logical cores, shared with other jobs (builds of other agents): figures are noisy, "
      "which is why prospect and its peers run interleaved in the same run and the tables lead with ratios.")
    w(f"- `uptime` at the start: `{m['uptime_start']}`")
    w(f"- `uptime` at the end: `{m['uptime_end']}`")
    w(f"- Python {m['python']}; " + ", ".join(f"{k} {val}" for k, val in v.items()) + "\n")
    w("## Command\n")
    w("```sh")
    w("./scripts/bench-peers            # makes .venv-peers, installs the peers from PyPI, builds prospect's Python")
    w("                                 # package (maturin), the prospect CLI and benchmarks/peers/native.cpp, runs, writes BENCHMARKS.md")
    w("```\n")
    w(f"This run: seed {args['seed']}, {args['configs']} configurations for FK, Jacobian and fork, "
      f"{args['collision_configs']} for collision, {args['ik_targets']} IK targets, {args['passes']} passes per row, "
      f"{args['rounds']} alternating rounds of the native program and `prospect bench --json`.\n")
    w("How it times: a row's inputs are run in chunks of 50 calls, and on each chunk prospect and its peers take turns "
      "(the order rotating), in the same process; a figure is the median per-call time over all chunks of all passes, so a chunk "
      "preempted by another job on the machine does not move it. IK is timed per target, as the median of three solves, the solvers "
      "taking turns on chunks of 10 targets. The native program and `prospect bench --json` run alternately, and each of their "
      "figures is the median over the rounds.\n")
    w("## Inputs (one seeded set for everyone)\n")
    w(f"- Robot: example-robot-data's real PR2 ({rep['n_links']} links; {rep['n_robot_geometries']} collision geometries, each mesh taken as its convex hull by every library). "
      "Arm: `torso_lift_link` → `r_gripper_tool_frame`, 7 joints.")
    w(f"- Kitchen: `assets/kitchen/boxes12.urdf` ({rep['n_boxes']} boxes).")
    w("- Arm configurations and whole-robot configurations uniform within the joint limits (continuous joints in [-π, π)); "
      f"collision configurations add a base pose (x, y in ±1.35 m, any yaw), so that {100 * rep['colliding_fraction']:.0f}% collide.")
    prm = rep["ik_params"]
    w(f"- IK targets: the tool pose (by Pinocchio's FK) of random arm configurations. Every solver starts from the same park pose, "
      f"must reach position ≤ {prm['position_tolerance']:g} m and orientation ≤ {prm['orientation_tolerance']:g} rad with every joint inside its limits, "
      f"and gets the same budget of {prm['iterations'] * prm['attempts']} iterations. The peers restart from the same "
      f"{prm['attempts'] - 1} seeded configurations after each {prm['iterations']} iterations; prospect restarts by its own rule "
      f"(40 iterations per attempt, `max_restarts={rep['prospect_max_restarts']}`). Every answer is checked the same way, by Pinocchio's FK. "
      "Pinocchio ships no IK solver: its row is the CLIK loop of Pinocchio's documentation (log6 error, Jlog6, damped least squares "
      f"with λ² = {prm['damping']:g}, `integrate`), clamped to the limits, written out in `benchmarks/peers/peers.py` and, the same, in `native.cpp`.")
    e = rep["fk_err"]
    w(f"- The same robot in every library: the tool-frame FK of Pinocchio differs from prospect's by at most {e['pinocchio']:.1e} m, "
      f"pybullet's by {e['pybullet']:.1e} m.\n")

    # ---- Python table
    w("## Through the Python APIs\n")
    w("Each call is one Python call of the library's documented API, inputs already in the library's form.\n")
    w("| row | prospect | µs | peer | µs | peer / prospect | note |")
    w("|---|---|---:|---|---:|---:|---|")
    for key, title, peers in PY_ROWS:
        d = rep[key]
        for p in peers:
            txt, r = ratio(d.get(p), d["prospect"])
            w(f"| {title} | {PROSPECT_API[key]} | {us(d['prospect'])} | {p}: {PEER_API[(key, p)]} | {us(d.get(p))} | {txt} | {note(f'{key}/{p}', r, ROW_NOTES.get((key, p), ''))} |")
    w("")

    # ---- IK
    w("### IK, right arm, same targets, starts, tolerances and budget\n")
    ik = rep["ik"]
    ours = ik["prospect"]
    w("| solver | solved (checked by Pinocchio) | median µs | mean µs | median: peer / prospect | mean: peer / prospect | note |")
    w("|---|---:|---:|---:|---:|---:|---|")
    w(f"| prospect `Robot.ik` (one Python call per target) | {100 * ours['success']:.1f}% | {us(ours['median_us'])} | {us(ours['mean_us'])} | | | |")
    b = ik["prospect ik_batch"]
    w(f"| prospect `Robot.ik_batch(threads=1)` | {100 * b['success']:.1f}% | – | {us(b['mean_us'])} | | | mean = batch time / targets |")
    labels = {"pinocchio": "Pinocchio: CLIK (log6, Jlog6, DLS, `integrate`) in Python", "pybullet": "pybullet: `calculateInverseKinematics` (DLS, `jointDamping` 1e-5)"}
    for p in ("pinocchio", "pybullet"):
        d = ik[p]
        tm, rm = ratio(d["median_us"], ours["median_us"])
        tn, rn = ratio(d["mean_us"], ours["mean_us"])
        extra = ""
        if d["success"] < ours["success"]:
            extra = f"solves {100 * (ours['success'] - d['success']):.1f} points fewer"
        w(f"| {labels[p]} | {100 * d['success']:.1f}% | {us(d['median_us'])} | {us(d['mean_us'])} | {tm} | {tn} | {note(f'ik/{p}', min(x for x in (rm, rn) if x is not None) if rm or rn else None, extra)} |")
    w("")

    # ---- collision
    w("### Collision: the real PR2's meshes (convex hulls) against the kitchen\n")
    w("Robot against kitchen only (no self-collision), touching counts, the answer is collide / free; each check includes "
      "setting the configuration and the FK. Agreement: the share of configurations where the library's answer equals prospect's.\n")
    c, ag = rep["collision"], rep["collision_agreement"]
    how = {
        "pinocchio + coal": "`pin.computeCollisions(model, data, BroadPhaseManager, q, True)`: FK, placements, coal's AABB tree + GJK in one call",
        "python-fcl": "Pinocchio FK + placements, `setTransform` per mesh, `DynamicAABBTreeCollisionManager.collide`",
        "pybullet": "`resetBasePositionAndOrientation` + `resetJointStatesMultiDof` + `performCollisionDetection` + `getContactPoints`",
    }
    w("| library | µs per check | peer / prospect | agreement with prospect | note |")
    w("|---|---:|---:|---:|---|")
    w(f"| prospect: `World.set_base` + `set_joints` + `in_collision` | {us(c['prospect'])} | | | |")
    for p in ("pinocchio + coal", "python-fcl", "pybullet"):
        txt, r = ratio(c[p], c["prospect"])
        dis = rep["collision_disagreements"][p]
        extra = ""
        if dis["n"]:
            extra = f"differs from prospect on {dis['n']} configurations" + ("" if p == "pinocchio + coal" else f"; on {dis['prospect_is_coal']} of them prospect gives coal's answer")
        w(f"| {p}: {how[p]} | {us(c[p])} | {txt} | {100 * ag[p]:.1f}% | {note(f'collision/{p}', r, extra)} |")
    w("")

    # ---- native
    nat, cli = rep.get("native"), rep.get("cli")
    if nat and cli:
        w("## Native: Pinocchio and coal from C++ beside prospect's Rust\n")
        w("Where Python's call overhead is most of a Python figure, the native libraries are timed too: "
          "`benchmarks/peers/native.cpp`, built by the script against the headers and shared libraries of the installed "
          "pin and coal wheels (no peer code vendored), on the same inputs as above. prospect's figures are "
          "`prospect bench --json` (Rust, the CLI): it times its own seeded inputs on the repository's PR2 description "
          "(the same kinematic tree and tool frames as the real PR2, checked by the pytest suite), so its rows are the same workload "
          "on different samples, except where the note says otherwise. Medians over the alternating rounds.\n")
        w("| row | prospect (Rust) µs | Pinocchio / coal (C++) µs | C++ / prospect | note |")
        w("|---|---:|---:|---:|---|")
        ik_note = (f"prospect: {cli.get('ik_targets', 1000):.0f} targets of its own, its default budget; C++: the {args['ik_targets']} targets "
                   "above, the same CLIK as in Python, the 1000-iteration budget")
        nrows = [
            ("FK of the tool frame", cli["fk_tool_us"], nat["fk_tool_us"], "nfk_tool", ""),
            ("Jacobian of the right arm", cli["jacobian_us"], nat["jacobian_us"], "njacobian", ""),
            ("IK median (success: prospect {:.1f}%, C++ CLIK {:.1f}%)".format(100 * cli["ik_success_rate"], 100 * nat["ik_success_checked"]), cli["ik_median_us"], nat["ik_median_us"], "nik", ik_note),
            ("IK mean", cli["ik_mean_us"], nat["ik_mean_us"], "nik_mean", ik_note),
            ("collision check, robot vs 12 boxes", cli["collision_us"], nat["collision_us"], "ncollision",
             f"not the same geometry: prospect's CLI uses the repository PR2's boxes and cylinders (bounding the meshes) at its own configurations "
             f"(colliding {100 * cli['collision_colliding_fraction']:.0f}%); C++ uses the real meshes' hulls on the configurations above (colliding {100 * nat['collision_colliding_fraction']:.0f}%, "
             f"agreement with prospect {100 * ag.get('coal (C++)', float('nan')):.1f}%)"),
            ("world fork", cli["fork_us"], nat["fork_us"], "nfork", "prospect: a fork of the breakfast world (`prospect bench`); C++: `Data` + `GeometryData` copy; " + PIN_FORK),
            ("world fork, kinematic state only", cli["fork_us"], nat["fork_data_us"], "nfork_data", "C++: a `Data` copy alone"),
        ]
        for title, ours_us, theirs_us, key, extra in nrows:
            txt, r = ratio(theirs_us, ours_us)
            w(f"| {title} | {us(ours_us)} | {us(theirs_us)} | {txt} | {note(key, r, extra)} |")
        for title, ours_us, theirs_us, key, extra in [
            ("FK of all links: prospect through Python", rep["fk_all"]["prospect"], nat["fk_all_us"], "nfk_all", ""),
            ("collision, real meshes, same configurations: prospect through Python", c["prospect"], nat["collision_us"], "ncollision_py",
             "prospect's Python figure (three calls: `set_base`, `set_joints`, `in_collision`) bounds its native time from above"),
        ]:
            txt, r = ratio(theirs_us, ours_us)
            w(f"| {title} | {us(ours_us)} | {us(theirs_us)} | {txt} | {note(key, r, extra)} |")
        w("")
        w("How much of each Python figure is the call: prospect's Python `Chain.fk` takes "
          f"{us(rep['fk_tool']['prospect'])} µs against {us(cli['fk_tool_us'])} µs in Rust; Pinocchio's "
          f"{us(rep['fk_tool']['pinocchio'])} µs against {us(nat['fk_tool_us'])} µs in C++.\n")
    return "\n".join(out) + "\n"


def headline(rep: dict[str, Any]) -> str:
    """The README's sentence of headline ratios (between its bench-peers markers)."""
    nat, cli, ik, c = rep.get("native"), rep.get("cli"), rep["ik"], rep["collision"]
    parts = []
    if nat and cli:
        parts.append(f"IK {ik_ratio(nat['ik_median_us'], cli['ik_median_us'])} faster (median) than a CLIK on Pinocchio in C++")
        parts.append(f"FK of the tool frame {ik_ratio(nat['fk_tool_us'], cli['fk_tool_us'])} and the Jacobian {ik_ratio(nat['jacobian_us'], cli['jacobian_us'])} faster than Pinocchio in C++")
        parts.append(f"a collision check of the real PR2's meshes against 12 boxes {ik_ratio(nat['collision_us'], c['prospect'])} faster than Pinocchio + coal's broad phase in C++ even when prospect is called from Python")
    parts.append(f"through Python, IK {ik_ratio(ik['pybullet']['median_us'], ik['prospect']['median_us'])} faster than pybullet's (median) with {100 * ik['prospect']['success']:.0f}% against {100 * ik['pybullet']['success']:.0f}% solved")
    ag = rep["collision_agreement"]
    behind = []
    for key, _, peers in PY_ROWS:
        for p in peers:
            d = rep[key]
            if d.get(p) is not None and d[p] < d["prospect"]:
                why = ""
                into = rep.get("fk_all_into", {})
                if key == "fk_all" and into.get(p) and into.get("prospect"):
                    # The same work with the same output form: both into a buffer.
                    how = "faster" if into[p] >= into["prospect"] else "slower"
                    ratio = max(into[p], into["prospect"]) / min(into[p], into["prospect"])
                    why = f"; into a preallocated buffer as {p} does, `Robot.fk_into`, {ratio:.1f}× {how}"
                behind.append(f"{TITLES[key]} vs {p} from Python ({d['prospect'] / d[p]:.1f}× slower, as a dict of new arrays{why})")
    tail = ("; behind on " + ", ".join(behind) + " (BENCHMARKS.md says why, row by row)") if behind else ""
    return (
        f"Beside its peers ([BENCHMARKS.md](BENCHMARKS.md), `./scripts/bench-peers`, one run on the same seeded inputs, real PR2; "
        f"load average {rep['machine']['load_start']} on 2 cores, so noisy): " + "; ".join(parts)
        + f"; collision answers agree with coal on {100 * ag['pinocchio + coal']:.1f}% of configurations" + tail + "."
    )


TITLES = {"fk_tool": "FK of the tool frame", "fk_all": "FK of all links", "jacobian": "the Jacobian", "fork": "a world fork"}


def ik_ratio(peer: float, ours: float) -> str:
    return f"{peer / ours:.0f}×" if peer / ours >= 10 else f"{peer / ours:.1f}×"

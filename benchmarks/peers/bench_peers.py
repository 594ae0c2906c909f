"""prospect beside Pinocchio, coal, python-fcl and pybullet, in one run, on
one set of seeded inputs (issue 8). Run by scripts/bench-peers, which makes
the virtualenv, builds prospect's Python package, the prospect CLI and the
native peer program (native.cpp); this file times everything and writes
BENCHMARKS.md.

Timing: a pass runs over all the inputs of a row in chunks of 50 calls; on
each chunk the implementations take turns (the order rotates), so the load
of the shared machine falls on all of them alike; a figure is the median
per-call time over the chunks of `--passes` passes. IK is timed per target
(median of three solves), the solvers taking turns on chunks of 10 targets. Ratios are peer / prospect:
above 1, prospect is faster."""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import sysconfig
import time
from pathlib import Path
from typing import Any, Callable, Optional

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(HERE))

import peers  # noqa: E402
from peers import ROOT_LINK, TOOL_LINK, IkParams  # noqa: E402

import prospect  # noqa: E402

BOXES12 = REPO / "assets" / "kitchen" / "boxes12.urdf"
PR2_TOML = REPO / "assets" / "robots" / "pr2" / "pr2.toml"
REAL_PR2_REL = Path("example-robot-data", "robots", "pr2_description", "urdf", "pr2.urdf")
BASE_RANGE = 1.35  # metres: base x, y in [-BASE_RANGE, BASE_RANGE], about half the configurations collide


def share_dir() -> Path:
    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    if not (share / REAL_PR2_REL).is_file():
        sys.exit(f"error: {share / REAL_PR2_REL} is missing (pip install example-robot-data)")
    return share


def load_average() -> str:
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


def uptime() -> str:
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return f"load average: {load_average()}"


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def in_limits(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return np.where(np.isfinite(lo), lo, -math.pi), np.where(np.isfinite(hi), hi, math.pi)


# ---------------------------------------------------------------- timing


CHUNK = 50  # calls timed together: short enough that most chunks run unpreempted


def interleaved(impls: dict[str, Callable[[int], Any]], n: int, passes: int) -> dict[str, float]:
    """Median µs per call of each implementation: `passes` passes over the n
    inputs in chunks of CHUNK calls, the implementations taking turns on each
    chunk (the order rotating); the median over all chunks."""
    names = list(impls)
    times: dict[str, list[float]] = {k: [] for k in names}
    turn = 0
    for _ in range(passes):
        for s in range(0, n, CHUNK):
            e = min(n, s + CHUNK)
            turn += 1
            for k in names[turn % len(names):] + names[: turn % len(names)]:
                f = impls[k]
                t = time.perf_counter_ns()
                for i in range(s, e):
                    f(i)
                times[k].append((time.perf_counter_ns() - t) / (e - s) / 1e3)
    return {k: float(np.median(v)) for k, v in times.items()}


# ---------------------------------------------------------------- the run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--configs", type=int, default=1000, help="FK, Jacobian and fork inputs")
    ap.add_argument("--collision-configs", type=int, default=500)
    ap.add_argument("--ik-targets", type=int, default=200)
    ap.add_argument("--passes", type=int, default=15)
    ap.add_argument("--native", type=Path, help="the compiled native.cpp")
    ap.add_argument("--prospect-cli", type=Path, help="the prospect binary (for `prospect bench --json`)")
    ap.add_argument("--rounds", type=int, default=3, help="alternating runs of the native program and `prospect bench`")
    ap.add_argument("--work", type=Path, default=Path("/tmp/bench-peers"))
    ap.add_argument("--out", type=Path, default=REPO / "BENCHMARKS.md")
    ap.add_argument("--readme", type=Path, help="README whose bench-peers markers get the headline ratios")
    ap.add_argument("--command", default="./scripts/bench-peers", help="the command to print in BENCHMARKS.md")
    a = ap.parse_args()
    a.work.mkdir(parents=True, exist_ok=True)
    load_start, uptime_start, started = load_average(), uptime(), time.time()

    share = share_dir()
    urdf = share / REAL_PR2_REL
    boxes = peers.kitchen_boxes(BOXES12)

    # ---- prospect
    robot = prospect.Robot.from_urdf(urdf)
    chain = robot.chain((ROOT_LINK, TOOL_LINK))
    arm_joints = list(chain.joint_names)
    world = prospect.World(robot, BOXES12)
    park = prospect.Robot.load(PR2_TOML).arms["right"].park
    assert park is not None
    lo, hi = chain.lower, chain.upper
    slo, shi = in_limits(lo, hi)

    # ---- the peers
    pn = peers.setup_pin(urdf, share, boxes, arm_joints)
    pb = peers.setup_bullet(urdf, share, BOXES12, arm_joints)
    fc = peers.setup_fcl(pn, boxes)
    pin = pn.pin
    n_geoms = peers.robot_geometry_count(pn, boxes)
    assert set(robot.collision_links) == {pn.planar_model.frames[g.parentFrame].name for g in list(pn.geom_model.geometryObjects)[:n_geoms]}

    # ---- one set of seeded inputs
    rng = np.random.default_rng(a.seed)
    variables = robot.variable_names
    limits = robot.variable_limits

    def whole_configuration() -> dict[str, float]:
        out = {}
        for name in variables:
            l, h = limits[name]
            out[name] = float(rng.uniform(l, h)) if math.isfinite(l) and math.isfinite(h) else float(rng.uniform(-math.pi, math.pi))
        return out

    arm_q = rng.uniform(slo, shi, size=(a.configs, 7))
    whole = [whole_configuration() for _ in range(a.configs)]
    ik_q = rng.uniform(slo, shi, size=(a.ik_targets, 7))
    targets = np.array([pn.tool_in_root(q) for q in ik_q])  # by Pinocchio, not prospect
    prm = IkParams(position_tolerance=1e-5, orientation_tolerance=1e-5, iterations=50, attempts=20, damping=1e-6)
    restarts = rng.uniform(slo, shi, size=(prm.attempts - 1, 7))
    bases = [(float(rng.uniform(-BASE_RANGE, BASE_RANGE)), float(rng.uniform(-BASE_RANGE, BASE_RANGE)), float(rng.uniform(-math.pi, math.pi))) for _ in range(a.collision_configs)]
    col = [whole_configuration() for _ in range(a.collision_configs)]

    # Each library's form of the same inputs (converted before timing).
    whole_vec = [np.array([c[v] for v in variables]) for c in whole]
    whole_pin = [pn.q_fixed(c) for c in whole]
    whole_bullet = [peers.bullet_whole_values(pb, c) for c in whole]
    arm_bullet = [[[v] for v in q] for q in arm_q]
    arm_list = [q.tolist() for q in arm_q]
    arm_pin = [pn.arm_q(q) for q in arm_q]
    col_pin = [pn.q_planar(b, c) for b, c in zip(bases, col)]
    col_bullet = [peers.bullet_whole_values(pb, c) for c in col]
    all_links_bullet = list(range(pb.p.getNumJoints(pb.robot, physicsClientId=pb.client)))
    zeros7 = [0.0] * 7

    # ---- checks that every library sees the same robot (untimed)
    fk_err = {"pinocchio": 0.0, "pybullet": 0.0}
    for k in range(min(50, a.configs)):
        ours = chain.fk(arm_q[k])
        fk_err["pinocchio"] = max(fk_err["pinocchio"], float(np.abs(pn.tool_in_root(arm_q[k]) - ours).max()))
        pb.p.resetJointStatesMultiDof(pb.arm, pb.arm_indices, arm_bullet[k], physicsClientId=pb.client)
        st = pb.p.getLinkState(pb.arm, pb.arm_tool, computeForwardKinematics=1, physicsClientId=pb.client)
        theirs = np.linalg.solve(pb.arm_root_in_world, peers.pose_of(pb.p, st[4], st[5]))
        fk_err["pybullet"] = max(fk_err["pybullet"], float(np.abs(theirs - ours).max()))
    print(f"tool-frame FK, largest difference to prospect: Pinocchio {fk_err['pinocchio']:.1e}, pybullet {fk_err['pybullet']:.1e}", flush=True)

    # ---- FK of the tool frame
    p_ = pb.p
    cl = pb.client
    fk_tool = interleaved(
        {
            "prospect": lambda i: chain.fk(arm_q[i]),
            "pinocchio": lambda i: (pin.forwardKinematics(pn.arm, pn.arm_data, arm_pin[i]), pin.updateFramePlacement(pn.arm, pn.arm_data, pn.arm_tool)),
            "pybullet": lambda i: (
                p_.resetJointStatesMultiDof(pb.arm, pb.arm_indices, arm_bullet[i], physicsClientId=cl),
                p_.getLinkState(pb.arm, pb.arm_tool, computeForwardKinematics=1, physicsClientId=cl),
            ),
        },
        a.configs, a.passes,
    )
    print("FK tool", fk_tool, flush=True)

    # ---- FK of all links
    link_frames = [(n, pn.model.getFrameId(n, pin.BODY)) for n in robot.link_names]
    fk_all = interleaved(
        {
            "prospect": lambda i: robot.fk(whole_vec[i]),
            "pinocchio": lambda i: pin.framesForwardKinematics(pn.model, pn.data, whole_pin[i]),
            # The same output as prospect's: a dict of link name to 4x4 numpy array.
            "pinocchio, as numpy": lambda i: (
                pin.framesForwardKinematics(pn.model, pn.data, whole_pin[i]),
                {n: pn.data.oMf[f].homogeneous for n, f in link_frames},
            ),
            "pybullet": lambda i: (
                p_.resetJointStatesMultiDof(pb.robot, pb.movable, whole_bullet[i], physicsClientId=cl),
                p_.getLinkStates(pb.robot, all_links_bullet, computeForwardKinematics=1, physicsClientId=cl),
            ),
        },
        a.configs, a.passes,
    )
    print("FK all", fk_all, flush=True)

    # ---- FK of all links into a preallocated buffer (Pinocchio's own form)
    link_buffer = np.empty((len(robot.link_names), 4, 4))
    fk_all_into = interleaved(
        {
            "prospect": lambda i: robot.fk_into(whole_vec[i], link_buffer),
            "pinocchio": lambda i: pin.framesForwardKinematics(pn.model, pn.data, whole_pin[i]),
        },
        a.configs, a.passes,
    )
    print("FK all into a buffer", fk_all_into, flush=True)

    # ---- Jacobian
    jac = interleaved(
        {
            "prospect": lambda i: chain.jacobian(arm_q[i]),
            "pinocchio": lambda i: pin.computeFrameJacobian(pn.arm, pn.arm_data, arm_pin[i], pn.arm_tool, pin.LOCAL_WORLD_ALIGNED),
            "pybullet": lambda i: p_.calculateJacobian(pb.arm, pb.arm_tool, [0.0, 0.0, 0.0], arm_list[i], zeros7, zeros7, physicsClientId=cl),
        },
        a.configs, a.passes,
    )
    print("Jacobian", jac, flush=True)

    # ---- IK
    def solution_ok(q: Optional[np.ndarray], target: np.ndarray) -> bool:
        """The one test of every solver's answer: Pinocchio's FK within both
        tolerances, every joint within its limits."""
        if q is None or not np.all(np.isfinite(q)) or np.any(q < lo) or np.any(q > hi):
            return False
        t = pn.tool_in_root(q)
        return bool(
            np.linalg.norm(t[:3, 3] - target[:3, 3]) <= prm.position_tolerance + 1e-9
            and peers.rotation_angle(t[:3, :3].T @ target[:3, :3]) <= prm.orientation_tolerance + 1e-9
        )

    root_w = pn.root_in_world
    bullet_root = pb.arm_root_in_world
    prospect_restarts = prm.iterations * prm.attempts // 40 - 1  # the same iteration budget at prospect's 40 per attempt

    def prospect_ik(t: np.ndarray) -> Optional[np.ndarray]:
        try:
            return robot.ik(chain, t, q0=park, max_restarts=prospect_restarts).q
        except prospect.IkNotConverged:
            return None

    park9, restarts9 = pn.arm_q(park), np.array([pn.arm_q(r) for r in restarts])
    lo9, hi9 = pn.arm_bounds(lo, hi)

    def pin_ik(i: int) -> Optional[np.ndarray]:
        q = peers.pin_clik(pn, pin.SE3(root_w @ targets[i]), park9, restarts9, lo9, hi9, prm)
        return None if q is None else pn.arm_angles(q)

    ik_solvers: dict[str, Callable[[int], Optional[np.ndarray]]] = {
        "prospect": lambda i: prospect_ik(targets[i]),
        "pinocchio": pin_ik,
        "pybullet": lambda i: peers.bullet_ik(pb, bullet_root @ targets[i], park, restarts, prm, lambda q, i=i: solution_ok(q, targets[i])),
    }
    ik_t: dict[str, list[float]] = {k: [] for k in ik_solvers}
    ik_ok: dict[str, int] = {k: 0 for k in ik_solvers}
    names = list(ik_solvers)
    # Each target solved three times by each solver: its time is the median
    # of the three (a preempted solve does not count, as in `prospect bench`),
    # its success that of the first. The solvers take turns on chunks of 10
    # targets, so that each runs with its own data in the caches.
    for c0 in range(0, a.ik_targets, 10):
        chunk = range(c0, min(a.ik_targets, c0 + 10))
        turn = c0 // 10
        for k in names[turn % 3:] + names[: turn % 3]:
            for i in chunk:
                three = []
                for r in range(3):
                    t0 = time.perf_counter_ns()
                    q = ik_solvers[k](i)
                    three.append((time.perf_counter_ns() - t0) / 1e3)
                    if r == 0:
                        ik_ok[k] += solution_ok(q, targets[i])
                ik_t[k].append(float(np.median(three)))
    # prospect's batch entry point on one thread, same targets (its mean per target).
    batch = []
    for _ in range(5):
        t0 = time.perf_counter_ns()
        qb, okb = robot.ik_batch(chain, targets, q0=park, threads=1, max_restarts=prospect_restarts)
        batch.append((time.perf_counter_ns() - t0) / 1e3 / a.ik_targets)
    batch_ok = sum(solution_ok(q, t) for q, t, o in zip(qb, targets, okb) if o)
    ik = {k: {"success": ik_ok[k] / a.ik_targets, "median_us": float(np.median(v)), "mean_us": float(np.mean(v))} for k, v in ik_t.items()}
    ik["prospect ik_batch"] = {"success": batch_ok / a.ik_targets, "median_us": float("nan"), "mean_us": float(np.median(batch))}
    print("IK", ik, flush=True)

    # ---- collision
    def prospect_collides(i: int) -> bool:
        world.set_base(*bases[i])
        world.set_joints(col[i])
        return world.in_collision(self_collision=False, objects=False)

    checks: dict[str, Callable[[int], bool]] = {
        "prospect": prospect_collides,
        "pinocchio + coal": lambda i: peers.pin_collides(pn, col_pin[i]),
        "python-fcl": lambda i: peers.fcl_collides(fc, pn, col_pin[i]),
        "pybullet": lambda i: peers.bullet_collides(pb, bases[i], col_bullet[i]),
    }
    answers = {k: np.array([f(i) for i in range(a.collision_configs)]) for k, f in checks.items()}
    col_t = interleaved(checks, a.collision_configs, max(3, a.passes // 3))
    colliding = float(answers["prospect"].mean())
    agreement = {k: float((v == answers["prospect"]).mean()) for k, v in answers.items()}
    # Where a peer disagrees with prospect: how often prospect's answer is coal's.
    disagreements = {
        k: {"n": int((v != answers["prospect"]).sum()), "prospect_is_coal": int(((v != answers["prospect"]) & (answers["prospect"] == answers["pinocchio + coal"])).sum())}
        for k, v in answers.items()
    }
    print("collision", col_t, agreement, flush=True)

    # ---- fork (each copy dropped at once; at most 100 per pass, the peers' copies take milliseconds)
    def bullet_fork(i: int) -> None:
        p_.removeState(p_.saveState(physicsClientId=cl), physicsClientId=cl)

    fork = interleaved(
        {
            "prospect": lambda i: world.fork(),
            "pinocchio + coal": lambda i: (pn.planar_data.copy(), pn.geom_data.copy()),
            "pinocchio, kinematics only": lambda i: pn.planar_data.copy(),
            "pybullet": bullet_fork,
        },
        min(a.configs, 100), max(3, a.passes // 3),
    )
    print("fork", fork, flush=True)

    # ---- native: the C++ program against prospect's own `prospect bench`
    native: Optional[dict[str, Any]] = None
    cli: Optional[dict[str, Any]] = None
    if a.native is not None and a.prospect_cli is not None:
        inputs = a.work / "inputs.txt"
        write_native_inputs(inputs, urdf, share, arm_joints, park9, prm, restarts9, np.array(arm_pin), whole_pin, col_pin, targets, boxes, lo9, hi9, a.passes)
        natives, clis = [], []
        for r in range(a.rounds):
            for which in (("native", "cli") if r % 2 == 0 else ("cli", "native")):
                if which == "native":
                    out = subprocess.run([str(a.native), str(inputs)], capture_output=True, text=True, check=True).stdout
                    natives.append(json.loads(out))
                else:
                    out = subprocess.run([str(a.prospect_cli), "bench", "--json", "--seed", str(a.seed)], capture_output=True, text=True, check=True).stdout
                    clis.append(json.loads(out))
            print(f"native round {r + 1}/{a.rounds}", flush=True)
        native = median_of(natives)
        cli = median_of(clis)
        native["collision_answers"] = natives[0]["collision_answers"]
        native["ik_success"] = natives[0]["ik_success"]
        # The native collision answers against prospect's (Python) ones, same configurations.
        agreement["coal (C++)"] = float((np.array(native["collision_answers"], dtype=bool) == answers["prospect"]).mean())
        native_ik_ok = sum(solution_ok(pn.arm_angles(np.array(q)), t) for q, t in zip(native["ik_solutions"], targets) if q is not None)
        native["ik_success_checked"] = native_ik_ok / a.ik_targets

    report = {
        "machine": {"cpu": cpu_model(), "cores": os.cpu_count(), "python": platform.python_version(), "uptime_start": uptime_start, "uptime_end": uptime(), "load_start": load_start, "load_end": load_average()},
        "versions": versions(),
        "args": {k: str(v) for k, v in vars(a).items()},
        "n_robot_geometries": n_geoms, "n_links": len(robot.link_names), "n_boxes": len(boxes),
        "fk_err": fk_err,
        "fk_tool": fk_tool, "fk_all": fk_all, "fk_all_into": fk_all_into, "jacobian": jac, "ik": ik, "ik_params": vars(prm), "prospect_max_restarts": prospect_restarts,
        "collision": col_t, "collision_agreement": agreement, "collision_disagreements": disagreements, "colliding_fraction": colliding,
        "fork": fork, "native": native, "cli": cli, "wall_s": time.time() - started,
        "commit": git_commit(),
    }
    (a.work / "results.json").write_text(json.dumps(report, indent=1, default=float))
    import report as rep  # noqa: E402

    text = rep.render(report)
    a.out.write_text(text)
    print(text)
    print(f"wrote {a.out} and {a.work / 'results.json'}")
    if a.readme is not None:
        update_readme(a.readme, rep.headline(report))


README_BEGIN, README_END = "<!-- bench-peers: written by scripts/bench-peers -->", "<!-- /bench-peers -->"


def update_readme(path: Path, line: str) -> None:
    """Replaces the text between the README's bench-peers markers."""
    if not path.is_file():
        print(f"{path}: no such file, not updated")
        return
    text = path.read_text()
    if README_BEGIN not in text or README_END not in text:
        print(f"{path}: no bench-peers markers, not updated")
        return
    head, rest = text.split(README_BEGIN, 1)
    _, tail = rest.split(README_END, 1)
    path.write_text(f"{head}{README_BEGIN}\n{line}\n{README_END}{tail}")
    print(f"updated the headline ratios in {path}")


def git_commit() -> str:
    """The checkout's commit (with `+changes` when tracked files differ from it)."""
    def git(*args: str) -> str:
        r = subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True)
        return r.stdout.strip() if r.returncode == 0 else ""
    head = git("rev-parse", "--short=12", "HEAD") or "unknown"
    return head + ("+changes" if git("status", "--porcelain", "--untracked-files=no") else "")


def median_of(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """Every numeric top-level figure: its median over the runs."""
    out: dict[str, Any] = {}
    for k, v in runs[0].items():
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out[k] = float(np.median([r[k] for r in runs]))
        else:
            out[k] = v
    return out


def versions() -> dict[str, str]:
    import importlib.metadata as md

    out = {}
    for d in ("pin", "coal", "python-fcl", "pybullet", "example-robot-data", "numpy", "prospect"):
        try:
            out[d] = md.version(d)
        except md.PackageNotFoundError:
            out[d] = "?"
    return out


def write_native_inputs(path: Path, urdf: Path, share: Path, arm_joints: list[str], park: np.ndarray, prm: IkParams, restarts: np.ndarray,
                        arm_q: np.ndarray, whole_pin: list[np.ndarray], col_pin: list[np.ndarray], targets: np.ndarray,
                        boxes: list[peers.Box], lo: np.ndarray, hi: np.ndarray, passes: int) -> None:
    """The inputs of native.cpp, as whitespace-separated text; configurations
    in Pinocchio's spaces (continuous joints as cos, sin), no limit as +-1e300."""

    def nums(a: Any) -> str:
        return " ".join(repr(float(np.clip(v, -1e300, 1e300))) for v in np.ravel(a))

    lines = [
        f"urdf {urdf}", f"share {share}", f"root {ROOT_LINK}", f"tool {TOOL_LINK}",
        "arm_joints " + " ".join(arm_joints),
        f"ik {prm.position_tolerance!r} {prm.orientation_tolerance!r} {prm.iterations} {prm.attempts} {prm.damping!r}",
        f"passes {passes}",
        "park " + nums(park), "lower " + nums(lo), "upper " + nums(hi),
        f"restarts {len(restarts)}", *(nums(r) for r in restarts),
        f"arm_q {len(arm_q)}", *(nums(q) for q in arm_q),
        f"whole_q {len(whole_pin)} {len(whole_pin[0])}", *(nums(q) for q in whole_pin),
        f"planar_q {len(col_pin)} {len(col_pin[0])}", *(nums(q) for q in col_pin),
        f"targets {len(targets)}", *(nums(t) for t in targets),
        f"boxes {len(boxes)}", *(f"{b.name} {nums(b.size)} {nums(b.pose)}" for b in boxes),
    ]
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()

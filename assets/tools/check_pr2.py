#!/usr/bin/env python3
"""Check that assets/robots/pr2/pr2.urdf has the kinematics of the real PR2.

    python assets/tools/check_pr2.py [--configs 1000] [--seed 0]

Needs `pin` (Pinocchio) and `example-robot-data` (refpaths.py says where the
reference is looked for). Three checks, each printed with its numbers; the exit code
is 1 if any fails:

1. structure: the same link names, and for every joint the same type, parent, child,
   origin, axis, limit and mimic, compared as floats (exact equality);
2. FK with mimic joints treated as independent joints: on N seeded random
   configurations within the limits (continuous joints in [-pi, pi]), the pose of
   every frame of the reference model (every link, both tool frames, the cameras)
   agrees with ours to <= 1e-9 in translation (m) and rotation (rad);
3. FK with Pinocchio's mimic support: the same, sampling only the actuated joints.
"""

from __future__ import annotations

import argparse
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent))
import refpaths  # noqa: E402

OURS = refpaths.ASSETS / "robots" / "pr2" / "pr2.urdf"
TOL = 1e-9
TOOL_FRAMES = ["r_gripper_tool_frame", "l_gripper_tool_frame"]


def joint_table(path: Path) -> tuple[set[str], dict[str, tuple]]:
    root = ET.parse(path).getroot()
    links = {l.get("name") for l in root.findall("link")}

    def nums(el, attr, default):
        return tuple(float(x) for x in (el.get(attr) if el is not None and el.get(attr) is not None else default).split())

    joints = {}
    for j in root.findall("joint"):
        jt = j.get("type")
        o = j.find("origin")
        entry = [jt, j.find("parent").get("link"), j.find("child").get("link"), nums(o, "xyz", "0 0 0"), nums(o, "rpy", "0 0 0")]
        if jt != "fixed":
            entry.append(nums(j.find("axis"), "xyz", "1 0 0"))
            lim = j.find("limit")
            entry.append(tuple(float(lim.get(k)) if lim is not None and lim.get(k) is not None else None for k in ("lower", "upper", "effort", "velocity")))
            m = j.find("mimic")
            entry.append(None if m is None else (m.get("joint"), float(m.get("multiplier", "1")), float(m.get("offset", "0"))))
        joints[j.get("name")] = tuple(entry)
    return links, joints


def check_structure(ref: Path, ours: Path) -> bool:
    rl, rj = joint_table(ref)
    ol, oj = joint_table(ours)
    ok = True
    if rl != ol:
        print(f"  links differ: only in reference {sorted(rl - ol)}, only in ours {sorted(ol - rl)}")
        ok = False
    if set(rj) != set(oj):
        print(f"  joints differ: only in reference {sorted(set(rj) - set(oj))}, only in ours {sorted(set(oj) - set(rj))}")
        ok = False
    bad = [n for n in rj if n in oj and rj[n] != oj[n]]
    for n in bad:
        print(f"  joint {n}: reference {rj[n]} ours {oj[n]}")
    ok = ok and not bad
    movable = sum(1 for v in rj.values() if v[0] != "fixed")
    mimic = sum(1 for v in rj.values() if v[0] != "fixed" and v[-1] is not None)
    print(f"  {len(rl)} links, {len(rj)} joints ({movable} movable, {mimic} mimic): {'identical' if ok else 'DIFFERENT'}")
    return ok


def sample(model: pin.Model, rng: np.random.Generator) -> dict[str, float]:
    """Random joint values within the limits, by joint name (continuous: [-pi, pi])."""
    values = {}
    for jid in range(1, model.njoints):
        j = model.joints[jid]
        name = model.names[jid]
        if j.nq == 2:  # continuous (revolute unbounded: cos, sin)
            values[name] = rng.uniform(-np.pi, np.pi)
        elif j.nq == 1:
            lo, hi = model.lowerPositionLimit[j.idx_q], model.upperPositionLimit[j.idx_q]
            values[name] = rng.uniform(lo, hi)
    return values


def to_q(model: pin.Model, values: dict[str, float]) -> np.ndarray:
    q = pin.neutral(model)
    for jid in range(1, model.njoints):
        j = model.joints[jid]
        name = model.names[jid]
        if name not in values:
            continue
        v = values[name]
        if j.nq == 2:
            q[j.idx_q : j.idx_q + 2] = (np.cos(v), np.sin(v))
        elif j.nq == 1:
            q[j.idx_q] = v
    return q


def frame_names(model: pin.Model) -> list[str]:
    return sorted({f.name for f in model.frames if f.name != "universe"})


def check_fk(ref: Path, ours: Path, n: int, seed: int, mimic: bool) -> bool:
    mr = pin.buildModelFromUrdf(str(ref), mimic=mimic)
    mo = pin.buildModelFromUrdf(str(ours), mimic=mimic)
    dr, do = mr.createData(), mo.createData()
    names = frame_names(mr)
    missing = [f for f in names if not mo.existFrame(f)]
    if missing:
        print(f"  frames missing in ours: {missing}")
        return False
    if set(mr.names) != set(mo.names):
        print(f"  joint sets differ: {sorted(set(mr.names) ^ set(mo.names))}")
        return False
    fr = [mr.getFrameId(f) for f in names]
    fo = [mo.getFrameId(f) for f in names]
    tool = [names.index(t) for t in TOOL_FRAMES]
    rng = np.random.default_rng(seed)
    worst_t = worst_r = tool_t = tool_r = 0.0
    worst_frame = ""
    for _ in range(n):
        vals = sample(mr, rng)
        qr, qo = to_q(mr, vals), to_q(mo, vals)
        pin.framesForwardKinematics(mr, dr, qr)
        pin.framesForwardKinematics(mo, do, qo)
        for k, (a, b) in enumerate(zip(fr, fo)):
            A, B = dr.oMf[a], do.oMf[b]
            et = float(np.linalg.norm(A.translation - B.translation))
            er = float(np.linalg.norm(pin.log3(A.rotation.T @ B.rotation)))
            if max(et, er) > max(worst_t, worst_r):
                worst_frame = names[k]
            worst_t, worst_r = max(worst_t, et), max(worst_r, er)
            if k in tool:
                tool_t, tool_r = max(tool_t, et), max(tool_r, er)
    ok = max(worst_t, worst_r) <= TOL
    label = "mimic joints follow their master" if mimic else "mimic joints independent"
    print(
        f"  {label}: {n} configs ({mr.nq} q), {len(names)} frames; tool frames max err "
        f"{tool_t:.2e} m / {tool_r:.2e} rad; all frames max err {worst_t:.2e} m / {worst_r:.2e} rad"
        f"{' at ' + worst_frame if worst_frame else ''}: {'OK' if ok else 'FAIL'} (tol {TOL:g})"
    )
    return ok


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--configs", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--ours", type=Path, default=OURS)
    args = ap.parse_args()
    ref = refpaths.reference_pr2_urdf()
    print(f"reference: {ref}\nours:      {args.ours}")
    print("structure:")
    ok = check_structure(ref, args.ours)
    print("forward kinematics:")
    ok &= check_fk(ref, args.ours, args.configs, args.seed, mimic=False)
    ok &= check_fk(ref, args.ours, args.configs, args.seed + 1, mimic=True)
    print("RESULT:", "PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Check the assets with Pinocchio and coal (independent of prospect's own code).

    python assets/tools/check_assets.py

1. every URDF under assets/ parses (Pinocchio model and collision geometry);
2. the PR2 in its park poses (torso at 0 / default / 0.3) has no self-collision
   under pr2.toml's collision filter, in particular none between an arm and the base
   or between the arms; the same holds for the real PR2's meshes (convex hulls);
3. the PR2 at the scene's initial base pose is free of the kitchen;
4. the breakfast scene: objects lie on their search surface, >= 2 cm apart, and their
   targets on the table; a PR2 standing 0.6 m in front of the counter (base centre to
   the counter's front face, facing it, abreast of the object) reaches every object's
   centre with some arm (position IK with Pinocchio, torso free), and a PR2 standing
   0.45 m from the table's edge reaches every target.
Exit code 1 if anything fails.
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent))
import refpaths  # noqa: E402

A = refpaths.ASSETS
PR2_URDF = A / "robots/pr2/pr2.urdf"
PR2_TOML = A / "robots/pr2/pr2.toml"
SCENE = A / "scenes/breakfast.toml"
FAIL = []


def report(ok: bool, text: str) -> None:
    print(("  ok   " if ok else "  FAIL ") + text)
    if not ok:
        FAIL.append(text)


def load(urdf: Path, pkg=None):
    m = pin.buildModelFromUrdf(str(urdf), mimic=True)
    g = pin.buildGeomFromUrdf(m, str(urdf), pin.COLLISION, package_dirs=pkg or [])
    return m, g


def link_of(m, o) -> str:
    return m.frames[o.parentFrame].name


def self_pairs(m, g, allow: set[tuple[str, str]]):
    for i, a in enumerate(g.geometryObjects):
        for j in range(i + 1, len(g.geometryObjects)):
            b = g.geometryObjects[j]
            la, lb = link_of(m, a), link_of(m, b)
            if la != lb and tuple(sorted((la, lb))) not in allow:
                g.addCollisionPair(pin.CollisionPair(i, j))


def colliding(m, g, q) -> list[tuple[str, str]]:
    d, gd = m.createData(), g.createData()
    pin.computeCollisions(m, d, g, gd, q, False)
    out = set()
    for k, cp in enumerate(g.collisionPairs):
        if gd.collisionResults[k].isCollision():
            out.add(tuple(sorted((link_of(m, g.geometryObjects[cp.first]), link_of(m, g.geometryObjects[cp.second])))))
    return sorted(out)


def q_of(m, values: dict[str, float]) -> np.ndarray:
    q = pin.neutral(m)
    for name, v in values.items():
        if not m.existJointName(name):
            continue
        j = m.joints[m.getJointId(name)]
        if j.nq == 2:
            q[j.idx_q : j.idx_q + 2] = (np.cos(v), np.sin(v))
        elif j.nq == 1:
            q[j.idx_q] = v
    return q


def base_se3(x, y, yaw) -> pin.SE3:
    return pin.SE3(pin.utils.rotate("z", yaw), np.array([x, y, 0.0]))


def parse_all() -> None:
    print("1. URDFs parse")
    for f in sorted(A.rglob("*.urdf")):
        try:
            m, g = load(f)
            report(True, f"{f.relative_to(A)}: {m.nframes} frames, {m.nq} q, {len(g.geometryObjects)} shapes")
        except Exception as e:  # noqa: BLE001
            report(False, f"{f.relative_to(A)}: {e}")


def park_checks(desc) -> dict[str, float]:
    print("2. park poses: self-collision under pr2.toml's filter")
    allow = {tuple(sorted(p)) for p in desc["collision_filter"]["allow"]}
    values = dict(desc.get("joint_defaults", {}))
    for arm in desc["arms"]:
        values.update(zip(arm["joints"], arm["park"]))
        lim = None
    m, g = load(PR2_URDF)
    self_pairs(m, g, allow)
    mr, gr = load(refpaths.reference_pr2_urdf(), [str(refpaths.reference_pr2_dir().parents[2])])
    for o in gr.geometryObjects:
        if hasattr(o.geometry, "buildConvexRepresentation"):
            o.geometry.buildConvexRepresentation(False)
            o.geometry = o.geometry.convex
    self_pairs(mr, gr, allow)
    for arm in desc["arms"]:
        for jn, v in zip(arm["joints"], arm["park"]):
            j = m.joints[m.getJointId(jn)]
            if j.nq == 1:
                lo, hi = m.lowerPositionLimit[j.idx_q], m.upperPositionLimit[j.idx_q]
                report(lo <= v <= hi, f"park {arm['name']}: {jn} = {v} within [{lo:.4f}, {hi:.4f}]")
    for torso in (0.0, values.get("torso_lift_joint", 0.15), 0.3):
        vals = dict(values, torso_lift_joint=torso)
        for label, mm, gg in (("ours", m, g), ("real meshes", mr, gr)):
            hits = colliding(mm, gg, q_of(mm, vals))
            report(not hits, f"torso {torso:.2f} ({label}, {len(gg.collisionPairs)} shape pairs): colliding {hits}")
        d = m.createData()
        pin.framesForwardKinematics(m, d, q_of(m, vals))
        arm_pts = np.array([d.oMf[i].translation for i, f in enumerate(m.frames) if f.name.startswith(("r_", "l_"))])
        print(f"       arm frames: lowest z {arm_pts[:, 2].min():.3f} m, |x| <= {np.abs(arm_pts[:, 0]).max():.3f}, |y| <= {np.abs(arm_pts[:, 1]).max():.3f}")
    return values


def env_shapes(urdf: Path):
    m, g = load(urdf)
    d, gd = m.createData(), g.createData()
    pin.updateGeometryPlacements(m, d, g, gd, pin.neutral(m))
    return [(link_of(m, o), o.geometry, gd.oMg[k]) for k, o in enumerate(g.geometryObjects)]


def robot_vs_env(base: pin.SE3, values, env) -> list[tuple[str, str]]:
    m, g = load(PR2_URDF)
    d, gd = m.createData(), g.createData()
    pin.updateGeometryPlacements(m, d, g, gd, q_of(m, values))
    hits = set()
    for k, o in enumerate(g.geometryObjects):
        M = base * gd.oMg[k]
        for name, geom, P in env:
            req, res = coal.CollisionRequest(), coal.CollisionResult()
            if coal.collide(o.geometry, M, geom, P, req, res):
                hits.add((link_of(m, o), name))
    return sorted(hits)


def reach(m, d, frame: str, base: pin.SE3, target: np.ndarray, arm_joints, seed_vals, torso_free=True):
    """Position-only DLS IK of the tool frame to `target` (world), torso free; returns error."""
    q = q_of(m, seed_vals)
    fid = m.getFrameId(frame)
    idx = [m.joints[m.getJointId(j)].idx_v for j in (["torso_lift_joint"] if torso_free else []) + arm_joints]
    local = base.inverse().act(target)
    best = np.inf
    for _ in range(300):
        pin.framesForwardKinematics(m, d, q)
        err = local - d.oMf[fid].translation
        best = min(best, float(np.linalg.norm(err)))
        if best < 1e-4:
            break
        J = pin.computeFrameJacobian(m, d, q, fid, pin.LOCAL_WORLD_ALIGNED)[:3, idx]
        dq = J.T @ np.linalg.solve(J @ J.T + 1e-4 * np.eye(3), err)
        v = np.zeros(m.nv)
        v[idx] = dq
        q = pin.integrate(m, q, v)
        q = np.clip(q, m.lowerPositionLimit, m.upperPositionLimit)
    return best


def scene_checks(desc, values) -> None:
    scene = tomllib.loads(SCENE.read_text())
    env = env_shapes(A / "kitchen/kitchen.urdf")
    print("3. initial base pose free of the kitchen")
    bx, by, byaw = scene["robot"]["base"]
    hits = robot_vs_env(base_se3(bx, by, byaw), values, env)
    report(not hits, f"base {scene['robot']['base']}: colliding {hits}")
    print("4. breakfast scene")
    boxes = {name: (geom, P) for name, geom, P in env}
    objs = {o["name"]: o for o in scene["objects"]}
    shapes = {}
    for o in scene["objects"]:
        om, og = load((SCENE.parent / o["model"]).resolve())
        geom = og.geometryObjects[0].geometry
        M = pin.SE3(pin.rpy.rpyToMatrix(*o["pose"]["rpy"]), np.array(o["pose"]["xyz"]))
        shapes[o["name"]] = (geom, M)
    names = list(shapes)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            dist = coal.distance(shapes[a][0], shapes[a][1], shapes[b][0], shapes[b][1], coal.DistanceRequest(), coal.DistanceResult())
            report(dist >= 0.02, f"{a} - {b}: {dist * 100:.1f} cm apart")
    tshapes = {t["object"]: (shapes[t["object"]][0], pin.SE3(pin.rpy.rpyToMatrix(*t["target"]["rpy"]), np.array(t["target"]["xyz"])))
               for t in scene["transport"]}
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            dist = coal.distance(tshapes[a][0], tshapes[a][1], tshapes[b][0], tshapes[b][1], coal.DistanceRequest(), coal.DistanceResult())
            report(dist >= 0.02, f"targets {a} - {b}: {dist * 100:.1f} cm apart")
    for t in scene["transport"]:
        o = objs[t["object"]]
        surf, P = boxes[t["search_surface"]]
        top = P.translation[2] + surf.halfSide[2]
        geom, M = shapes[o["name"]]
        bottom = M.translation[2] - (geom.halfSide[2] if isinstance(geom, coal.Box) else geom.halfLength)
        inside = np.all(np.abs(M.translation[:2] - P.translation[:2]) <= surf.halfSide[:2])
        report(abs(bottom - top) < 1e-6 and inside, f"{o['name']} stands on {t['search_surface']} (bottom {bottom:.4f}, top {top:.4f})")
        tsurf, TP = boxes[t["target"]["surface"]]
        ttop = TP.translation[2] + tsurf.halfSide[2]
        txyz = np.array(t["target"]["xyz"])
        tb = txyz[2] - (geom.halfSide[2] if isinstance(geom, coal.Box) else geom.halfLength)
        tin = np.all(np.abs(txyz[:2] - TP.translation[:2]) <= tsurf.halfSide[:2])
        report(abs(tb - ttop) < 1e-6 and tin, f"{o['name']} target on {t['target']['surface']} (bottom {tb:.4f}, top {ttop:.4f})")
    m = pin.buildModelFromUrdf(str(PR2_URDF), mimic=True)
    d = m.createData()
    counter, CP = boxes["sink_area_surface"]
    front_x = CP.translation[0] - counter.halfSide[0]
    table, TP = boxes["dining_table_surface"]
    table_north = TP.translation[1] + table.halfSide[1]
    for t in scene["transport"]:
        o = objs[t["object"]]
        xyz = np.array(o["pose"]["xyz"])
        base = base_se3(front_x - 0.6, xyz[1], 0.0)
        errs = {arm["name"]: reach(m, d, arm["tool_frame"], base, xyz, arm["joints"], values) for arm in desc["arms"]}
        free = robot_vs_env(base, values, env)
        report(min(errs.values()) < 1e-3 and not free,
               f"{o['name']}: from base ({front_x - 0.6:.2f}, {xyz[1]:.2f}, 0) [{xyz[0] - front_x + 0.6:.2f} m ahead], "
               f"IK position error right {errs['right']:.1e} m, left {errs['left']:.1e} m; base free: {not free}")
        txyz = np.array(t["target"]["xyz"])
        tbase = base_se3(txyz[0], table_north + 0.45, -np.pi / 2)
        terrs = {arm["name"]: reach(m, d, arm["tool_frame"], tbase, txyz, arm["joints"], values) for arm in desc["arms"]}
        tfree = robot_vs_env(tbase, values, env)
        report(min(terrs.values()) < 1e-3 and not tfree,
               f"{o['name']} target: from base ({txyz[0]:.2f}, {table_north + 0.45:.2f}, -pi/2), IK position error "
               f"right {terrs['right']:.1e} m, left {terrs['left']:.1e} m; base free: {not tfree}")


def main() -> int:
    parse_all()
    desc = tomllib.loads(PR2_TOML.read_text())
    values = park_checks(desc)
    scene_checks(desc, values)
    print("RESULT:", "PASS" if not FAIL else f"FAIL ({len(FAIL)})")
    return 0 if not FAIL else 1


if __name__ == "__main__":
    sys.exit(main())

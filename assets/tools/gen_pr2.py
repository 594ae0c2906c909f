#!/usr/bin/env python3
"""Generate assets/robots/pr2/pr2.urdf from the real PR2 description.

    python assets/tools/gen_pr2.py            # writes assets/robots/pr2/pr2.urdf
    python assets/tools/gen_pr2.py --report   # also prints the fit of every shape

What is taken from the reference (example-robot-data's pr2.urdf, see refpaths.py):
the kinematic tree, i.e. every link name and every joint's name, type, parent,
child, origin, axis, limit and mimic, numerically identical (floats are parsed and
written back with repr, which round-trips exactly).

What is ours: the collision shapes. For every link that has a collision mesh in the
reference, the generator samples points on the mesh surface and covers them with a
few axis-aligned boxes in the link frame (a greedy split that minimises the total
box volume), then pads each box by PAD metres. The result covers the real link
(every sampled surface point lies inside a box) and stays close to it (see
--report: the box volume against the mesh volume). No meshes, no visuals, no
inertials, no gazebo or transmission tags are written.
"""

from __future__ import annotations

import argparse
import struct
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import refpaths  # noqa: E402

OUT = refpaths.ASSETS / "robots" / "pr2" / "pr2.urdf"
PAD = 0.003  # metres added on each side of every fitted shape
SAMPLES = 20000  # surface points per mesh
SEED = 7
# Most boxes a link may get, and the least gain (fraction of the link's current box
# volume) that justifies one more split.
FIT = {
    "torso_lift_link": (4, 0.05),
    "upper_arm_link": (4, 0.05),
    "forearm_link": (3, 0.05),
    "head_tilt_link": (3, 0.05),
    "head_pan_link": (3, 0.05),
}
DEFAULT_FIT = (2, 0.05)
# Links whose shapes follow a partition of the mesh instead of the greedy boxes:
# each part (a predicate on link-frame points) gets its own shape, "box" (the part's
# AABB) or "zcyl" (a cylinder about the link's z axis through the link origin, which
# a pan joint turns without changing it). The partitions come from the meshes'
# vertex levels (print them with --levels LINK):
#   base_link: the chamfered body up to z 0.23, the rear step to 0.263, the column at
#     the back up to 0.656 and the base-laser bump in front to 0.295; a single box
#     over all of it is 7 cm too high over the front corners, where the arms reach.
#   shoulder_pan_link: the counterweight drum below z -0.18 is round (r 0.129 about
#     the pan axis); a box's corners would hit the other shoulder when panning.
PARTS = {
    "base_link": [
        (lambda p: p[:, 2] <= 0.2305, "box"),
        (lambda p: (p[:, 2] > 0.2305) & (p[:, 0] > 0.1), "box"),
        (lambda p: (p[:, 2] > 0.2305) & (p[:, 2] <= 0.2635) & (p[:, 0] <= 0.1), "box"),
        (lambda p: (p[:, 2] > 0.2635) & (p[:, 0] <= 0.1), "box"),
    ],
    "shoulder_pan_link": [
        (lambda p: p[:, 2] <= -0.18, "zcyl"),
        (lambda p: p[:, 2] > -0.18, "box"),
    ],
}
CYL_RPY = {0: (0.0, np.pi / 2, 0.0), 1: (np.pi / 2, 0.0, 0.0), 2: (0.0, 0.0, 0.0)}


# ---------------------------------------------------------------- meshes


def read_stl(path: Path) -> np.ndarray:
    """Triangles (n, 3, 3) of an ASCII or binary STL."""
    data = path.read_bytes()
    if data[:5] == b"solid" and b"facet" in data[:512]:
        verts = [
            [float(x) for x in line.split()[1:4]]
            for line in data.decode(errors="replace").splitlines()
            if line.strip().startswith("vertex")
        ]
        return np.asarray(verts, dtype=float).reshape(-1, 3, 3)
    (n,) = struct.unpack("<I", data[80:84])
    rec = np.dtype([("n", "<3f4"), ("v", "<9f4"), ("a", "<u2")])
    arr = np.frombuffer(data[84 : 84 + n * 50], dtype=rec)
    return arr["v"].reshape(-1, 3, 3).astype(float)


def rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def floats(text: str | None, default: str) -> list[float]:
    return [float(x) for x in (text if text is not None else default).split()]


def collision_triangles(link: ET.Element) -> np.ndarray | None:
    """All collision geometry of a reference link as triangles in the link frame."""
    tris = []
    for col in link.findall("collision"):
        origin = col.find("origin")
        xyz = np.array(floats(origin.get("xyz") if origin is not None else None, "0 0 0"))
        rot = rpy_matrix(*floats(origin.get("rpy") if origin is not None else None, "0 0 0"))
        geom = col.find("geometry")[0]
        if geom.tag == "mesh":
            t = read_stl(refpaths.resolve_ref_mesh(geom.get("filename")))
            t = t * np.array(floats(geom.get("scale"), "1 1 1"))
        elif geom.tag == "box":
            sx, sy, sz = (v / 2 for v in floats(geom.get("size"), "0 0 0"))
            c = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
            faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
                     (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
            t = c[np.array(faces)]
        else:
            raise ValueError(f"unexpected reference geometry {geom.tag} in {link.get('name')}")
        tris.append(t @ rot.T + xyz)
    return np.concatenate(tris) if tris else None


def sample_surface(tris: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    area = 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)
    keep = area > 1e-12
    tris, area = tris[keep], area[keep]
    idx = rng.choice(len(tris), size=n, p=area / area.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    t = tris[idx]
    pts = t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + v[:, None] * (t[:, 2] - t[:, 0])
    return np.concatenate([pts, tris.reshape(-1, 3)])  # the corners make the extremes exact


# ---------------------------------------------------------------- box fitting


def aabb(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return p.min(0), p.max(0)


def vol(p: np.ndarray) -> float:
    lo, hi = aabb(p)
    return float(np.prod(hi - lo + 2 * PAD))


def best_split(p: np.ndarray) -> tuple[float, np.ndarray, np.ndarray] | None:
    best = None
    for axis in range(3):
        for q in np.linspace(0.04, 0.96, 24):
            t = np.quantile(p[:, axis], q)
            a, b = p[p[:, axis] <= t], p[p[:, axis] > t]
            if len(a) < 20 or len(b) < 20:
                continue
            v = vol(a) + vol(b)
            if best is None or v < best[0]:
                best = (v, a, b)
    return best


def fit_boxes(points: np.ndarray, max_boxes: int, min_gain: float) -> list[tuple[np.ndarray, np.ndarray]]:
    parts = [points]
    while len(parts) < max_boxes:
        total = sum(vol(p) for p in parts)
        cands = []
        for i, p in enumerate(parts):
            s = best_split(p)
            if s is not None:
                cands.append((vol(p) - s[0], i, s))
        if not cands:
            break
        gain, i, (_, a, b) = max(cands, key=lambda c: c[0])
        if gain < min_gain * total:
            break
        parts[i : i + 1] = [a, b]
    boxes = []
    for p in parts:
        lo, hi = aabb(p)
        boxes.append((lo - PAD, hi + PAD))
    return boxes


def fit_zcyl(points: np.ndarray):
    """The cylinder about the link's z axis (through the origin) around the points."""
    lo, hi = aabb(points)
    radius = float(np.hypot(points[:, 0], points[:, 1]).max()) + PAD
    centre = np.array([0.0, 0.0, (lo[2] + hi[2]) / 2])
    return ("cylinder", centre, radius, float(hi[2] - lo[2]) + 2 * PAD, 2)


def fit_parts(points: np.ndarray, parts) -> list:
    shapes, claimed = [], np.zeros(len(points), dtype=bool)
    for pred, kind in parts:
        sel = pred(points)
        claimed |= sel
        part = points[sel]
        if kind == "zcyl":
            shapes.append(fit_zcyl(part))
        else:
            lo, hi = aabb(part)
            shapes.append(("box", lo - PAD, hi + PAD))
    if not claimed.all():
        raise ValueError(f"{(~claimed).sum()} points in no part")
    return shapes


def outside_distance(points: np.ndarray, shape) -> np.ndarray:
    if shape[0] == "box":
        _, lo, hi = shape
        return np.linalg.norm(np.maximum(np.maximum(lo - points, points - hi), 0.0), axis=1)
    _, centre, radius, length, axis = shape
    rel = points - centre
    others = [i for i in range(3) if i != axis]
    dr = np.maximum(np.linalg.norm(rel[:, others], axis=1) - radius, 0.0)
    da = np.maximum(np.abs(rel[:, axis]) - length / 2, 0.0)
    return np.hypot(dr, da)


def shape_volume(shape) -> float:
    if shape[0] == "box":
        return float(np.prod(shape[2] - shape[1]))
    return float(np.pi * shape[2] ** 2 * shape[3])


def coverage(points: np.ndarray, shapes) -> float:
    """Largest distance (m) of a point outside every shape."""
    worst = np.full(len(points), np.inf)
    for shape in shapes:
        worst = np.minimum(worst, outside_distance(points, shape))
    return float(worst.max())


def hull_volume(tris: np.ndarray) -> float | None:
    """Volume of the mesh's convex hull (what prospect uses for a mesh), if coal is there."""
    try:
        import coal  # type: ignore
    except ImportError:
        return None
    pts = coal.StdVec_Vec3s()
    for p in np.unique(tris.reshape(-1, 3).round(7), axis=0):
        pts.append(np.asarray(p, dtype=float))
    return float(coal.Convex.convexHull(pts, True, None).computeVolume())


# ---------------------------------------------------------------- writing


def fmt(values: list[float]) -> str:
    return " ".join(repr(float(v)) for v in values)


def shape_key(name: str) -> str:
    for side in ("r_", "l_"):
        if name.startswith(side):
            return name[len(side):]
    return name


def generate(report: bool) -> str:
    ref_path = refpaths.reference_pr2_urdf()
    ref = ET.parse(ref_path).getroot()
    rng = np.random.default_rng(SEED)
    out = [
        '<?xml version="1.0"?>',
        "<!-- Generated by assets/tools/gen_pr2.py: do not edit by hand.",
        "     Kinematics (links, joint origins, axes, limits, mimic) are those of the real PR2",
        "     description (example-robot-data, upstream pr2/pr2_common, BSD); the collision",
        "     shapes are boxes fitted here around its meshes. Check: assets/tools/check_pr2.py -->",
        '<robot name="pr2">',
    ]
    rows = []
    for link in ref.findall("link"):
        name = link.get("name")
        tris = collision_triangles(link)
        if tris is None:
            out.append(f'  <link name="{name}"/>')
            continue
        pts = sample_surface(tris, SAMPLES, rng)
        key = shape_key(name)
        if key in PARTS:
            shapes = fit_parts(pts, PARTS[key])
        else:
            shapes = [("box", lo, hi) for lo, hi in fit_boxes(pts, *FIT.get(key, DEFAULT_FIT))]
        out.append(f'  <link name="{name}">')
        for shape in shapes:
            out.append("    <collision>")
            if shape[0] == "box":
                c, s = (shape[1] + shape[2]) / 2, shape[2] - shape[1]
                out.append(f'      <origin xyz="{" ".join(f"{v:.4f}" for v in c)}" rpy="0 0 0"/>')
                out.append(f'      <geometry><box size="{" ".join(f"{v:.4f}" for v in s)}"/></geometry>')
            else:
                _, c, radius, length, axis = shape
                out.append(f'      <origin xyz="{" ".join(f"{v:.4f}" for v in c)}" rpy="{fmt(CYL_RPY[axis])}"/>')
                out.append(f'      <geometry><cylinder radius="{radius:.4f}" length="{length:.4f}"/></geometry>')
            out.append("    </collision>")
        out.append("  </link>")
        if report:
            check = sample_surface(tris, SAMPLES, np.random.default_rng(SEED + 1))
            rows.append((name, len(shapes), hull_volume(tris), sum(map(shape_volume, shapes)), coverage(check, shapes)))
    for joint in ref.findall("joint"):
        name, jtype = joint.get("name"), joint.get("type")
        parent, child = joint.find("parent").get("link"), joint.find("child").get("link")
        origin = joint.find("origin")
        xyz = floats(origin.get("xyz") if origin is not None else None, "0 0 0")
        rpy = floats(origin.get("rpy") if origin is not None else None, "0 0 0")
        out.append(f'  <joint name="{name}" type="{jtype}">')
        out.append(f'    <parent link="{parent}"/>')
        out.append(f'    <child link="{child}"/>')
        out.append(f'    <origin xyz="{fmt(xyz)}" rpy="{fmt(rpy)}"/>')
        if jtype != "fixed":
            axis = joint.find("axis")
            out.append(f'    <axis xyz="{fmt(floats(axis.get("xyz") if axis is not None else None, "1 0 0"))}"/>')
            lim = joint.find("limit")
            if lim is not None:
                attrs = [f'{k}="{float(lim.get(k))!r}"' for k in ("lower", "upper", "effort", "velocity") if lim.get(k) is not None]
                out.append(f"    <limit {' '.join(attrs)}/>")
            mimic = joint.find("mimic")
            if mimic is not None:
                out.append(
                    f'    <mimic joint="{mimic.get("joint")}" multiplier="{float(mimic.get("multiplier", "1"))!r}" '
                    f'offset="{float(mimic.get("offset", "0"))!r}"/>'
                )
        out.append("  </joint>")
    out.append("</robot>")
    if report:
        print(f"{'link':34s} shapes  hull_l  ours_l  ours/hull  uncovered_mm")
        for name, n, hv, sv, cov in rows:
            hs = f"{hv*1e3:7.2f}" if hv else "      -"
            ratio = f"{sv/hv:9.2f}" if hv else "        -"
            print(f"{name:34s} {n:6d} {hs} {sv*1e3:7.2f}  {ratio}  {cov*1e3:12.3f}")
        hv_all = sum(r[2] or 0 for r in rows)
        sv_all = sum(r[3] for r in rows)
        print(f"{'total':34s}        {hv_all*1e3:7.2f} {sv_all*1e3:7.2f}  {sv_all/max(hv_all,1e-12):9.2f}")
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--report", action="store_true", help="print the fit of every link's boxes")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args()
    text = generate(args.report)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

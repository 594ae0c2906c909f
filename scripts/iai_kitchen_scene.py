#!/usr/bin/env python3
"""Writes the breakfast scene in the real IAI kitchen (helper of
scripts/check-iai-kitchen; standard library only).

    scripts/iai_kitchen_scene.py scene KITCHEN_DIR OUT_FILE [--breakfast assets/scenes/breakfast.toml]
    scripts/iai_kitchen_scene.py summary EXPERIMENT_JSON   # the with/without figures

The objects, their grasps, the transport order, the noise and the timing are
the built-in breakfast scene's (read from its file). Everything that depends
on the kitchen is derived from KITCHEN_DIR/kitchen.urdf and its collision
meshes (OBJ, STL), with every joint at zero:

- The surfaces are the two links named ``*_surface`` of the sink counter
  (search surface) and of the kitchen island (target surface): the top face of
  each one's collision box.
- The robot starts at the floor point midway between the two surfaces'
  centres, facing the sink counter; if any collision geometry lower than 2 m
  comes within the robot's footprint radius (its description's
  ``[base] footprint_radius``) plus 0.15 m of it, the nearest free point of a
  5 cm grid instead.
- Each surface's front edge is the side of its box nearest the robot's start.
  The objects stand in a row along it, in the transport order, their x axis
  (the side the front grasp comes from) along the edge's inward normal, their
  near side 5 cm behind the edge.
- A spot on a surface is usable when the kitchen's collision geometry under
  the object's footprint (grown by 1 cm) is flat at the surface's height:
  every point of a 1 cm grid over it has a top (the highest triangle above
  it, among those reaching lower than 0.4 m above the surface; the surface
  boxes themselves left out) within 1 cm of the surface and on the counter's
  own link (the surface link's parent), no triangle that overlaps it rises
  more than 1 cm above the surface, and none of another link reaches within
  1 cm of it. This keeps the objects off the sink and its drainboard, the
  stove and the rims (other links set into the counter), while the drawers
  under it and upper cabinets do not count.
- The row takes the longest run of usable spots along the edge (checked with
  the widest and deepest footprint of the row), spread evenly over it with
  equal gaps, and each object is checked again with its own footprint.
- An object rests 1 mm above the highest point of that geometry under its
  footprint (the counter's mesh top is a few mm above the surface box: an
  object at the box's height would be inside the counter).

Prints one line per derived quantity to stdout; exits 2 with a one-line
error naming the file when the kitchen does not fit these rules.
"""

from __future__ import annotations

import argparse
import json
import math
import struct
import sys
import tomllib
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

Vec = tuple[float, float, float]
Mat = tuple[Vec, Vec, Vec]
Tri = tuple[Vec, Vec, Vec]

SETBACK = 0.05  # the objects' near side behind the front edge
FOOTPRINT_MARGIN = 0.01  # the footprint checked, grown by this much
FLAT_TOLERANCE = 0.01  # the top under a footprint within this of the surface
OBSTACLE_BAND = 0.4  # geometry reaching lower than this above the surface counts
REST_CLEARANCE = 0.001  # an object rests this far above the geometry under it
GRID = 0.01  # the flatness grid
SCAN_STEP = 0.01  # spots along the edge
ROBOT_MARGIN = 0.15  # free floor around the robot's footprint radius
ROBOT_HEIGHT = 2.0  # geometry lower than this can touch the robot
MIN_GAP = 0.05  # the least gap between two objects of a row


class SceneError(Exception):
    """The kitchen does not fit the rules of the module docstring."""


@dataclass(frozen=True)
class Pose:
    """A rigid transform: rotation matrix and translation."""

    rot: Mat
    pos: Vec

    def apply(self, p: Vec) -> Vec:
        """The point p transformed."""
        r = self.rot
        return (
            r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2] + self.pos[0],
            r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2] + self.pos[1],
            r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2] + self.pos[2],
        )

    def then(self, other: Pose) -> Pose:
        """self * other (other expressed in self's frame)."""
        a, b = self.rot, other.rot
        rot = tuple(
            tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3)
        )
        return Pose(rot, self.apply(other.pos))  # type: ignore[arg-type]


IDENTITY = Pose(((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), (0.0, 0.0, 0.0))


def floats(text: str | None, default: str, n: int = 3) -> list[float]:
    """n numbers from a URDF attribute."""
    values = [float(v) for v in (text if text is not None else default).split()]
    if len(values) != n:
        raise SceneError(f"expected {n} numbers, got {text!r}")
    return values


def origin(elem: ET.Element | None) -> Pose:
    """The pose of a URDF <origin> (identity when absent)."""
    xyz = floats(elem.get("xyz") if elem is not None else None, "0 0 0")
    r, p, y = floats(elem.get("rpy") if elem is not None else None, "0 0 0")
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rot: Mat = (
        (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        (-sp, cp * sr, cp * cr),
    )
    return Pose(rot, (xyz[0], xyz[1], xyz[2]))


def box_triangles(size: Vec) -> list[Tri]:
    """The 12 triangles of a box of this size centred at the origin."""
    hx, hy, hz = size[0] / 2, size[1] / 2, size[2] / 2
    c = [(sx * hx, sy * hy, sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    faces = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    out: list[Tri] = []
    for a, b, d, e in faces:
        out += [(c[a], c[b], c[d]), (c[a], c[d], c[e])]
    return out


def read_obj(path: Path) -> list[Tri]:
    """The triangles of a Wavefront OBJ file (polygons fanned)."""
    verts: list[Vec] = []
    tris: list[Tri] = []
    for line in path.read_text(errors="replace").splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v":
            verts.append((float(parts[1]), float(parts[2]), float(parts[3])))
        elif parts[0] == "f":
            idx = [int(p.split("/")[0]) for p in parts[1:]]
            idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
            for k in range(1, len(idx) - 1):
                tris.append((verts[idx[0]], verts[idx[k]], verts[idx[k + 1]]))
    return tris


def read_stl(path: Path) -> list[Tri]:
    """The triangles of an STL file, binary or ASCII."""
    data = path.read_bytes()
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if 84 + 50 * count == len(data):
            tris: list[Tri] = []
            for i in range(count):
                v = struct.unpack_from("<12f", data, 84 + 50 * i)
                tris.append(((v[3], v[4], v[5]), (v[6], v[7], v[8]), (v[9], v[10], v[11])))
            return tris
    pts = [
        (float(w[1]), float(w[2]), float(w[3]))
        for w in (line.split() for line in data.decode(errors="replace").splitlines())
        if len(w) == 4 and w[0] == "vertex"
    ]
    return [(pts[i], pts[i + 1], pts[i + 2]) for i in range(0, len(pts) - 2, 3)]


def mesh_path(uri: str, kitchen: Path, urdf: Path) -> Path:
    """A mesh filename resolved as the kitchen's package folder."""
    if uri.startswith("package://"):
        rest = uri[len("package://") :].split("/", 1)
        return kitchen / (rest[1] if len(rest) > 1 else "")
    if uri.startswith("file://"):
        return Path(uri[len("file://") :])
    return urdf.parent / uri


@dataclass
class Kitchen:
    """The collision triangles of every link in the world frame, and the
    surface boxes (world pose and size)."""

    triangles: dict[str, list[Tri]]
    boxes: dict[str, tuple[Pose, Vec]]
    parents: dict[str, str]


def load_kitchen(kitchen: Path) -> Kitchen:
    """Reads kitchen.urdf and its collision meshes, every joint at zero."""
    urdf = kitchen / "kitchen.urdf"
    root = ET.parse(urdf).getroot()
    parent: dict[str, tuple[str, Pose]] = {}
    for j in root.findall("joint"):
        child, par = j.find("child"), j.find("parent")
        if child is None or par is None:
            raise SceneError(f"{urdf}: joint {j.get('name')} without parent or child")
        parent[str(child.get("link"))] = (str(par.get("link")), origin(j.find("origin")))
    cache: dict[str, Pose] = {}

    def world(link: str) -> Pose:
        if link not in cache:
            if link in parent:
                p, t = parent[link]
                cache[link] = world(p).then(t)
            else:
                cache[link] = IDENTITY
        return cache[link]

    triangles: dict[str, list[Tri]] = {}
    boxes: dict[str, tuple[Pose, Vec]] = {}
    for link in root.findall("link"):
        name = str(link.get("name"))
        for col in link.findall("collision"):
            geom = col.find("geometry")
            if geom is None or len(geom) == 0:
                continue
            g = geom[0]
            pose = world(name).then(origin(col.find("origin")))
            if g.tag == "box":
                sx, sy, sz = floats(g.get("size"), "")
                local = box_triangles((sx, sy, sz))
                boxes.setdefault(name, (pose, (sx, sy, sz)))
            elif g.tag == "mesh":
                path = mesh_path(str(g.get("filename")), kitchen, urdf)
                if path.suffix.lower() == ".obj":
                    local = read_obj(path)
                elif path.suffix.lower() == ".stl":
                    local = read_stl(path)
                else:
                    raise SceneError(f"{path}: only OBJ and STL collision meshes are read here")
                k = floats(g.get("scale"), "1 1 1")
                local = [
                    tuple((v[0] * k[0], v[1] * k[1], v[2] * k[2]) for v in t)  # type: ignore[misc]
                    for t in local
                ]
            elif g.tag == "cylinder":
                r, h = float(str(g.get("radius"))), float(str(g.get("length")))
                local = box_triangles((2 * r, 2 * r, h))  # its bounding box
            elif g.tag == "sphere":
                r = float(str(g.get("radius")))
                local = box_triangles((2 * r, 2 * r, 2 * r))
            else:
                raise SceneError(f"{urdf}: link {name}: unknown geometry <{g.tag}>")
            triangles.setdefault(name, []).extend(
                (pose.apply(t[0]), pose.apply(t[1]), pose.apply(t[2])) for t in local
            )
    return Kitchen(triangles, boxes, {c: p for c, (p, _) in parent.items()})


@dataclass(frozen=True)
class Rect:
    """A horizontal rectangle: centre, unit axes u and v, half extents."""

    cx: float
    cy: float
    u: tuple[float, float]
    v: tuple[float, float]
    hu: float
    hv: float

    def point(self, s: float, t: float) -> tuple[float, float]:
        """The point at s along u and t along v from the centre."""
        return (self.cx + s * self.u[0] + t * self.v[0], self.cy + s * self.u[1] + t * self.v[1])

    def local(self, x: float, y: float) -> tuple[float, float]:
        """(s, t) of a world point."""
        dx, dy = x - self.cx, y - self.cy
        return (dx * self.u[0] + dy * self.u[1], dx * self.v[0] + dy * self.v[1])

    def corners(self) -> list[tuple[float, float]]:
        """The four corners, in order around."""
        return [self.point(a * self.hu, b * self.hv) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]


@dataclass(frozen=True)
class Surface:
    """A support surface: its link, its top rectangle and height."""

    name: str
    rect: Rect
    top: float


def surface(kitchen: Kitchen, name: str) -> Surface:
    """The top face of a surface link's collision box (which must be level)."""
    if name not in kitchen.boxes:
        raise SceneError(f"no collision box on link {name}")
    pose, size = kitchen.boxes[name]
    z_axis = (pose.rot[0][2], pose.rot[1][2], pose.rot[2][2])
    if abs(abs(z_axis[2]) - 1.0) > 1e-6:
        raise SceneError(f"surface {name}: its box is not level")
    u = (pose.rot[0][0], pose.rot[1][0])
    v = (pose.rot[0][1], pose.rot[1][1])
    rect = Rect(pose.pos[0], pose.pos[1], u, v, size[0] / 2, size[1] / 2)
    return Surface(name, rect, pose.pos[2] + abs(z_axis[2]) * size[2] / 2)


def clip_max_z(tri: Tri, rect: Rect) -> float | None:
    """The highest point of the triangle's part above the rectangle (None if
    it does not overlap it): Sutherland-Hodgman in the rectangle's frame."""
    poly = [(*rect.local(p[0], p[1]), p[2]) for p in tri]
    for axis, sign, bound in ((0, 1, rect.hu), (0, -1, rect.hu), (1, 1, rect.hv), (1, -1, rect.hv)):
        out: list[tuple[float, float, float]] = []
        for i, a in enumerate(poly):
            b = poly[(i + 1) % len(poly)]
            da, db = bound - sign * a[axis], bound - sign * b[axis]
            if da >= 0:
                out.append(a)
            if (da >= 0) != (db >= 0):
                f = da / (da - db)
                out.append((a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])))
        poly = out
        if not poly:
            return None
    return max(p[2] for p in poly)


def top_at(tris: list[tuple[Tri, bool]], x: float, y: float) -> tuple[float, bool] | None:
    """The height of the highest triangle over the point (x, y) and its flag,
    None if none is over it."""
    best: tuple[float, bool] | None = None
    for (a, b, c), flag in tris:
        d = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1])
        if abs(d) < 1e-12:
            continue
        l1 = ((b[1] - c[1]) * (x - c[0]) + (c[0] - b[0]) * (y - c[1])) / d
        l2 = ((c[1] - a[1]) * (x - c[0]) + (a[0] - c[0]) * (y - c[1])) / d
        l3 = 1 - l1 - l2
        if min(l1, l2, l3) >= -1e-9:
            z = l1 * a[2] + l2 * b[2] + l3 * c[2]
            if best is None or z > best[0]:
                best = (z, flag)
    return best


class HeightField:
    """The kitchen's geometry that can touch an object on one surface, and
    which of it is the counter's own (the surface link's parent link)."""

    def __init__(self, kitchen: Kitchen, surf: Surface, skip: set[str]) -> None:
        self.surface = surf
        big = Rect(surf.rect.cx, surf.rect.cy, surf.rect.u, surf.rect.v, surf.rect.hu + 0.05, surf.rect.hv + 0.05)
        counter = kitchen.parents.get(surf.name)
        self.tris: list[tuple[Tri, bool, tuple[float, float, float, float]]] = [
            (t, link == counter, (min(p[0] for p in t), max(p[0] for p in t), min(p[1] for p in t), max(p[1] for p in t)))
            for link, tris in kitchen.triangles.items()
            if link not in skip
            for t in tris
            if min(p[2] for p in t) < surf.top + OBSTACLE_BAND and clip_max_z(t, big) is not None
        ]

    def rest_height(self, rect: Rect) -> float | None:
        """The height an object with this footprint rests at, or None when the
        geometry under it is not flat at the surface's height."""
        grown = Rect(rect.cx, rect.cy, rect.u, rect.v, rect.hu + FOOTPRINT_MARGIN, rect.hv + FOOTPRINT_MARGIN)
        top = self.surface.top
        highest = top
        near: list[tuple[Tri, bool]] = []
        xs, ys = [c[0] for c in grown.corners()], [c[1] for c in grown.corners()]
        for t, own, (x0, x1, y0, y1) in self.tris:
            if x1 < min(xs) or x0 > max(xs) or y1 < min(ys) or y0 > max(ys):
                continue
            z = clip_max_z(t, grown)
            if z is None:
                continue
            if z > top + FLAT_TOLERANCE or (not own and z > top - FLAT_TOLERANCE):
                return None
            highest = max(highest, z)
            near.append((t, own))
        ns, nt = max(1, math.ceil(2 * grown.hu / GRID)), max(1, math.ceil(2 * grown.hv / GRID))
        for i in range(ns + 1):
            for j in range(nt + 1):
                x, y = grown.point(-grown.hu + 2 * grown.hu * i / ns, -grown.hv + 2 * grown.hv * j / nt)
                hit = top_at(near, x, y)
                if hit is None or not hit[1] or abs(hit[0] - top) > FLAT_TOLERANCE:
                    return None
        return highest + REST_CLEARANCE


@dataclass(frozen=True)
class Item:
    """A breakfast object: name, half extents along its x and y, half height."""

    name: str
    hx: float
    hy: float
    hz: float


def object_extents(name: str, model: Path) -> Item:
    """The half extents of an object's first collision shape (box or upright cylinder)."""
    root = ET.parse(model).getroot()
    g = root.find("link/collision/geometry")
    if g is None or len(g) == 0:
        raise SceneError(f"{model}: no collision geometry")
    shape = g[0]
    if shape.tag == "box":
        sx, sy, sz = floats(shape.get("size"), "")
        return Item(name, sx / 2, sy / 2, sz / 2)
    if shape.tag == "cylinder":
        r, h = float(str(shape.get("radius"))), float(str(shape.get("length")))
        return Item(name, r, r, h / 2)
    raise SceneError(f"{model}: a <{shape.tag}>; only boxes and cylinders are laid out here")


def front_edge(surf: Surface, towards: tuple[float, float]) -> Rect:
    """The surface's rectangle re-framed so that u is its inward normal from
    the side nearest the point and v runs along that side."""
    r = surf.rect
    best: tuple[float, Rect] | None = None
    for u, v, hu, hv in (
        (r.u, r.v, r.hu, r.hv),
        ((-r.u[0], -r.u[1]), (-r.v[0], -r.v[1]), r.hu, r.hv),
        (r.v, (-r.u[0], -r.u[1]), r.hv, r.hu),
        ((-r.v[0], -r.v[1]), r.u, r.hv, r.hu),
    ):
        mid = (r.cx - hu * u[0], r.cy - hu * u[1])  # the side the normal u enters from
        d = math.hypot(mid[0] - towards[0], mid[1] - towards[1])
        if best is None or d < best[0]:
            best = (d, Rect(r.cx, r.cy, u, v, hu, hv))
    assert best is not None
    return best[1]


def footprint(edge: Rect, item: Item, t: float, depth: float) -> Rect:
    """An object's footprint at t along the edge, its centre depth behind it."""
    x, y = edge.point(-edge.hu + depth, t)
    return Rect(x, y, edge.u, edge.v, item.hx, item.hy)


def lay_out_row(field: HeightField, edge: Rect, items: list[Item]) -> list[tuple[Item, float, float, float]]:
    """(item, x, y, z) of each object in a row along the edge (rules above)."""
    probe = Item("probe", max(i.hx for i in items), max(i.hy for i in items), 0.0)
    depth = SETBACK + probe.hx
    steps = int(2 * (edge.hv - probe.hy) / SCAN_STEP)
    ts = [-edge.hv + probe.hy + k * SCAN_STEP for k in range(steps + 1)]
    usable = [field.rest_height(footprint(edge, probe, t, depth)) is not None for t in ts]
    best, start = (0, -1, -1), None
    for k, ok in enumerate(usable + [False]):
        if ok and start is None:
            start = k
        elif not ok and start is not None:
            best = max(best, (k - start, start, k - 1))
            start = None
    if best[0] == 0:
        raise SceneError(f"surface {field.surface.name}: no flat spot for a {2 * probe.hy:.2f} m wide object")
    lo, hi = ts[best[1]] - probe.hy, ts[best[2]] + probe.hy
    widths = sum(2 * i.hy for i in items)
    gap = (hi - lo - widths) / (len(items) + 1)
    if gap < MIN_GAP:
        raise SceneError(
            f"surface {field.surface.name}: its longest flat run ({hi - lo:.2f} m) is too short for the row"
        )
    out = []
    t = lo
    for item in items:
        t += gap + item.hy
        rect = footprint(edge, item, t, SETBACK + item.hx)
        z = field.rest_height(rect)
        if z is None:
            raise SceneError(f"surface {field.surface.name}: {item.name} at ({rect.cx:.3f}, {rect.cy:.3f}) is not flat")
        out.append((item, rect.cx, rect.cy, z + item.hz))
        t += item.hy
    return out


def free_start(kitchen: Kitchen, x: float, y: float, radius: float) -> tuple[float, float]:
    """The nearest point of a 5 cm grid around (x, y) that no geometry lower
    than ROBOT_HEIGHT comes within radius of (in the horizontal)."""
    boxes = [
        (min(p[0] for p in t), max(p[0] for p in t), min(p[1] for p in t), max(p[1] for p in t))
        for tris in kitchen.triangles.values()
        for t in tris
        if min(p[2] for p in t) < ROBOT_HEIGHT
    ]

    def free(px: float, py: float) -> bool:
        for x0, x1, y0, y1 in boxes:
            dx, dy = max(x0 - px, 0.0, px - x1), max(y0 - py, 0.0, py - y1)
            if dx * dx + dy * dy < radius * radius:
                return False
        return True

    for ring in range(0, 41):
        cands = [
            (x + 0.05 * i, y + 0.05 * j)
            for i in range(-ring, ring + 1)
            for j in range(-ring, ring + 1)
            if max(abs(i), abs(j)) == ring
        ]
        cands.sort(key=lambda p: math.hypot(p[0] - x, p[1] - y))
        for p in cands:
            if free(*p):
                return p
    raise SceneError(f"no free floor within 2 m of ({x:.2f}, {y:.2f})")


def toml_value(v: Any) -> str:
    """A TOML literal for a string, number, bool or list of them."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise SceneError(f"cannot write {v!r} as TOML")


def toml_table(name: str, table: dict[str, Any]) -> list[str]:
    """A table and its sub-tables, in TOML."""
    lines = [f"[{name}]"]
    subs = []
    for k, v in table.items():
        if isinstance(v, dict):
            subs.append((k, v))
        else:
            lines.append(f"{k} = {toml_value(v)}")
    for k, v in subs:
        lines += toml_table(f"{name}.{k}", v)
    return lines


def heading(d: tuple[float, float]) -> float:
    """The yaw of a horizontal direction, in (-pi, pi]."""
    yaw = math.atan2(d[1], d[0])
    return math.pi if yaw <= -math.pi + 1e-9 else yaw


def pose(x: float, y: float, z: float, yaw: float) -> dict[str, list[float]]:
    """A scene pose, rounded to 0.1 mm and 0.0001 rad."""
    return {"xyz": [round(x, 4), round(y, 4), round(z, 4)], "rpy": [0.0, 0.0, round(yaw, 4)]}


def build(kitchen_dir: Path, breakfast_file: Path) -> tuple[str, list[str]]:
    """The scene's TOML text and the lines that report the derivation."""
    kitchen = load_kitchen(kitchen_dir)
    surfaces = [n for n in kitchen.boxes if n.endswith("_surface")]
    sink = next((n for n in surfaces if n.startswith("sink")), None)
    island = next((n for n in surfaces if n.startswith("kitchen_island")), None)
    if sink is None or island is None:
        raise SceneError(f"{kitchen_dir / 'kitchen.urdf'}: no sink and island surfaces among {surfaces}")
    src, dst = surface(kitchen, sink), surface(kitchen, island)
    breakfast = tomllib.loads(breakfast_file.read_text())
    base_dir = breakfast_file.parent
    robot_file = (base_dir / breakfast["robot"]["description"]).resolve()
    radius = float(tomllib.loads(robot_file.read_text())["base"]["footprint_radius"]) + ROBOT_MARGIN
    sx, sy = free_start(kitchen, (src.rect.cx + dst.rect.cx) / 2, (src.rect.cy + dst.rect.cy) / 2, radius)
    src_edge, dst_edge = front_edge(src, (sx, sy)), front_edge(dst, (sx, sy))
    start_yaw = heading(src_edge.u)
    objects = {o["name"]: o for o in breakfast["objects"]}
    order = [t["object"] for t in breakfast["transport"]]
    items = [object_extents(n, (base_dir / objects[n]["model"]).resolve()) for n in order]
    skip = set(surfaces)
    picks = lay_out_row(HeightField(kitchen, src, skip), src_edge, items)
    places = lay_out_row(HeightField(kitchen, dst, skip), dst_edge, items)
    src_yaw = heading(src_edge.u)
    dst_yaw = heading(dst_edge.u)

    report = [
        f"surface {src.name}: top at z {src.top:.3f}, {2 * src.rect.hu:.3f} x {2 * src.rect.hv:.3f} m around "
        f"({src.rect.cx:.3f}, {src.rect.cy:.3f})",
        f"surface {dst.name}: top at z {dst.top:.3f}, {2 * dst.rect.hu:.3f} x {2 * dst.rect.hv:.3f} m around "
        f"({dst.rect.cx:.3f}, {dst.rect.cy:.3f})",
        f"robot start: ({sx:.2f}, {sy:.2f}), yaw {start_yaw:.3f} (free floor {radius:.2f} m around)",
    ]
    for (item, x, y, z), (_, tx, ty, tz) in zip(picks, places):
        report.append(
            f"{item.name}: from ({x:.3f}, {y:.3f}) resting at {z - item.hz:.4f} "
            f"to ({tx:.3f}, {ty:.3f}) resting at {tz - item.hz:.4f}"
        )

    lines = [
        "# The breakfast scene in the real IAI kitchen, written by scripts/iai_kitchen_scene.py",
        "# (the objects, grasps, order, noise and timing of assets/scenes/breakfast.toml; poses",
        "# derived from the kitchen's URDF and meshes: see the script's docstring).",
        f'name = "{breakfast["name"]}_iai_kitchen"',
        f"environment = {toml_value(str((kitchen_dir / 'kitchen.urdf').resolve()))}",
        f"surfaces = {toml_value([src.name, dst.name])}",
        "",
        "[robot]",
        f"description = {toml_value(str(robot_file))}",
        f"base = {toml_value([round(sx, 4), round(sy, 4), round(start_yaw, 4)])}",
    ]
    for item, x, y, z in picks:
        o = objects[item.name]
        lines += [
            "",
            "[[objects]]",
            f"name = {toml_value(item.name)}",
            f"type = {toml_value(o['type'])}",
            f"model = {toml_value(str((base_dir / o['model']).resolve()))}",
            f"pose = {toml_value(pose(x, y, z, src_yaw))}",
        ]
        for key in ("grasps", "grasp_frame"):
            if key in o:
                lines.append(f"{key} = {toml_value(o[key])}")
    for item, x, y, z in places:
        target = {"surface": dst.name, **pose(x, y, z, dst_yaw)}
        lines += [
            "",
            "[[transport]]",
            f"object = {toml_value(item.name)}",
            f"search_surface = {toml_value(src.name)}",
            f"target = {toml_value(target)}",
        ]
    for key in ("noise", "timing"):
        if key in breakfast:
            lines += [""] + toml_table(key, breakfast[key])
    return "\n".join(lines) + "\n", report


def estimate(e: dict[str, float], scale: float, digits: int) -> str:
    """An estimate of the experiment's JSON as value [low, high]."""
    f = f"{{:.{digits}f}}"
    return f"{f.format(e['value'] * scale)} [{f.format(e['ci_low'] * scale)}, {f.format(e['ci_high'] * scale)}]"


def summary(result: dict[str, Any]) -> list[str]:
    """The with and without figures of `prospect experiment --json`."""
    ways = (("without projection", result["without_projection"]), ("with projection", result["with_projection"]))
    rows = [
        ("delivered [%]", "success_rate", 100.0, 1),
        ("failures per run (collision + reachability)", "failures_per_run", 1.0, 2),
        ("  collision", "collision_failures_per_run", 1.0, 2),
        ("  reachability", "reachability_failures_per_run", 1.0, 2),
        ("every failure per run (slips and perception too)", "all_failures_per_run", 1.0, 2),
        ("simulated runtime per run [s]", "sim_runtime_per_run_s", 1.0, 1),
    ]
    out = [
        f"experiment: {result['runs']} runs each way, seed {result['seed']}, "
        f"{result['rollouts']} rollouts per batch, cost {result['cost']}, {result['wall_s']:.2f} s wall "
        "(95% intervals in brackets)",
        f"{'':50s} {ways[0][0]:>24s} {ways[1][0]:>24s}",
    ]
    for label, key, scale, digits in rows:
        out.append(f"{label:50s} {estimate(ways[0][1][key], scale, digits):>24s} {estimate(ways[1][1][key], scale, digits):>24s}")
    w = ways[1][1]
    if "projection_wall_ms_per_object" in w:
        out.append(f"{'projection wall time per object [ms]':50s} {'':>24s} {estimate(w['projection_wall_ms_per_object'], 1.0, 2):>24s}")
    if "rollouts_per_object" in w:
        out.append(f"{'rollouts per object':50s} {'':>24s} {estimate(w['rollouts_per_object'], 1.0, 1):>24s}")
    if "fidelity" in w:
        fid = w["fidelity"]
        out.append(f"{'projection fidelity (first try delivered) [%]':50s} {'':>24s} {estimate(fid['first_try_success_rate'], 100.0, 1):>24s}")
    before, after = ways[0][1]["failures_per_run"]["value"], w["failures_per_run"]["value"]
    if after > 0:
        out.append(f"with projection: {before / after:.1f}x fewer collision and reachability failures per run")
    objects = sorted(set(ways[0][1].get("per_object", {})) | set(w.get("per_object", {})))
    for name in objects:
        cells = [
            estimate(way["per_object"][name]["success_rate"], 100.0, 1) if name in way.get("per_object", {}) else "-"
            for _, way in ways
        ]
        out.append(f"{'  delivered [%]: ' + name:50s} {cells[0]:>24s} {cells[1]:>24s}")
    return out


def main() -> int:
    """Parses the arguments, then writes the scene and prints the derivation,
    or prints the summary of an experiment's JSON."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    scene = sub.add_parser("scene", help="write the scene")
    scene.add_argument("kitchen", type=Path, help="the IAI kitchen folder (with kitchen.urdf)")
    scene.add_argument("out", type=Path, help="the scene file to write")
    repo = Path(__file__).resolve().parent.parent
    scene.add_argument("--breakfast", type=Path, default=repo / "assets/scenes/breakfast.toml")
    summ = sub.add_parser("summary", help="print the figures of `prospect experiment --json`")
    summ.add_argument("json", type=Path, help="the experiment's JSON output")
    args = ap.parse_args()
    if args.command == "summary":
        try:
            print("\n".join(summary(json.loads(args.json.read_text()))))
        except (OSError, KeyError, TypeError, ValueError) as e:
            print(f"iai_kitchen_scene: {args.json}: not the JSON of prospect experiment ({e})", file=sys.stderr)
            return 2
        return 0
    try:
        text, report = build(args.kitchen, args.breakfast)
    except (SceneError, OSError, KeyError, ValueError, ET.ParseError, tomllib.TOMLDecodeError) as e:
        print(f"iai_kitchen_scene: {args.kitchen}: {e}", file=sys.stderr)
        return 2
    args.out.write_text(text)
    print("\n".join(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())

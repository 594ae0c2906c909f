"""prospect's collision answer against coal (hpp-fcl) (issue 2's must-show):
the real PR2 with its meshes as convex hulls against the 12-box kitchen, on
1000 seeded configurations (base pose and joints) of which about half
collide; the collide / no-collide answers agree on >= 99.9% of them.

Both sides check the same thing: the links that have collision geometry in
the real URDF (prospect's convex hull of each mesh, coal's qhull hull of the
same STL), robot against environment only (no self-collision), touching
counts as collision, link poses from Pinocchio's FK on the coal side (shown
equal to prospect's by test_kinematics_pinocchio.py)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import BOXES12
from refmodels import all_joint_values, pin_configuration, random_configuration, urdf_joints

import prospect

N_CONFIGS = 1000
AGREEMENT = 0.999
SEED = 7
BASE_RANGE = 1.35  # metres: base x and y drawn in [-BASE_RANGE, BASE_RANGE]


def origin(el: Any) -> np.ndarray:
    """The 4x4 transform of a URDF <origin> (fixed-axis roll, pitch, yaw)."""
    t = np.eye(4)
    if el is None:
        return t
    x, y, z = (float(v) for v in el.attrib.get("xyz", "0 0 0").split())
    r, p, w = (float(v) for v in el.attrib.get("rpy", "0 0 0").split())
    cr, sr, cp, sp, cw, sw = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(w), math.sin(w)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cw, -sw, 0], [sw, cw, 0], [0, 0, 1]])
    t[:3, :3] = rz @ ry @ rx
    t[:3, 3] = (x, y, z)
    return t


@dataclass
class Geom:
    link: str
    local: np.ndarray  # collision origin in the link frame
    shape: Any  # a coal geometry


def resolve(uri: str, urdf: Path) -> Path:
    if uri.startswith("package://"):
        pkg, rest = uri[len("package://"):].split("/", 1)
        for d in urdf.parents:
            if (d / pkg / rest).is_file():
                return d / pkg / rest
        raise FileNotFoundError(uri)
    return urdf.parent / uri


def coal_geometry(coal: Any, g: Any, urdf: Path, hulls: dict[Path, Any]) -> Any:
    if g.tag == "box":
        return coal.Box(*(float(v) for v in g.attrib["size"].split()))
    if g.tag == "cylinder":
        return coal.Cylinder(float(g.attrib["radius"]), float(g.attrib["length"]))
    if g.tag == "sphere":
        return coal.Sphere(float(g.attrib["radius"]))
    assert g.tag == "mesh", g.tag
    assert "scale" not in g.attrib
    path = resolve(g.attrib["filename"], urdf)
    if path not in hulls:
        bvh = coal.MeshLoader().load(str(path))
        bvh.buildConvexHull(False, "Qt")
        hulls[path] = bvh.convex
    return hulls[path]


def collision_geometries(coal: Any, urdf: Path) -> list[Geom]:
    hulls: dict[Path, Any] = {}
    out = []
    for link in ET.parse(urdf).getroot().findall("link"):
        for c in link.findall("collision"):
            out.append(Geom(link.attrib["name"], origin(c.find("origin")), coal_geometry(coal, c.find("geometry")[0], urdf, hulls)))
    return out


def transform(coal: Any, t: np.ndarray) -> Any:
    return coal.Transform3s(np.ascontiguousarray(t[:3, :3]), np.ascontiguousarray(t[:3, 3]))


def planar(x: float, y: float, yaw: float) -> np.ndarray:
    t = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    t[:2, :2] = [[c, -s], [s, c]]
    t[:2, 3] = (x, y)
    return t


@pytest.fixture(scope="module")
def setup(coal: Any, pin: Any, real_pr2: prospect.Robot, real_pr2_urdf: Path) -> dict[str, Any]:
    robot_geoms = collision_geometries(coal, real_pr2_urdf)
    kitchen = [(g, transform(coal, g.local)) for g in collision_geometries(coal, BOXES12)]
    model = pin.buildModelFromUrdf(str(real_pr2_urdf))
    return {
        "robot": robot_geoms,
        "kitchen": kitchen,
        "model": model,
        "data": model.createData(),
        "joints": urdf_joints(real_pr2_urdf),
        "world": prospect.World(real_pr2, BOXES12),
    }


def test_same_link_set(setup: dict[str, Any], real_pr2: prospect.Robot) -> None:
    assert {g.link for g in setup["robot"]} == set(real_pr2.collision_links)
    assert len(setup["kitchen"]) == 12


def coal_check(coal: Any, pin: Any, s: dict[str, Any], base: tuple[float, float, float], q: dict[str, float]) -> tuple[bool, float, list[tuple[str, str]]]:
    """coal's answer: any robot geometry against any box, the smallest
    distance among the pairs, and the colliding pairs."""
    model, data = s["model"], s["data"]
    pin.framesForwardKinematics(model, data, pin_configuration(pin, model, all_joint_values(q, s["joints"])))
    t_base = planar(*base)
    pairs, dmin = [], math.inf
    for g in s["robot"]:
        t = t_base @ data.oMf[model.getFrameId(g.link, pin.BODY)].homogeneous @ g.local
        tf = transform(coal, t)
        for box, tb in s["kitchen"]:
            req, res = coal.CollisionRequest(), coal.CollisionResult()
            if coal.collide(g.shape, tf, box.shape, tb, req, res):
                pairs.append((g.link, box.link))
                dmin = min(dmin, 0.0)
            else:
                dreq, dres = coal.DistanceRequest(), coal.DistanceResult()
                dmin = min(dmin, coal.distance(g.shape, tf, box.shape, tb, dreq, dres))
    return bool(pairs), dmin, pairs


def test_collision_agrees_with_coal(coal: Any, pin: Any, setup: dict[str, Any], real_pr2: prospect.Robot) -> None:
    rng = np.random.default_rng(SEED)
    limits = real_pr2.variable_limits
    world = setup["world"]
    agree, ours_hits, coal_hits = 0, 0, 0
    disagreements = []
    near = []  # coal's smallest distance of the configurations that do not collide
    for k in range(N_CONFIGS):
        base = (float(rng.uniform(-BASE_RANGE, BASE_RANGE)), float(rng.uniform(-BASE_RANGE, BASE_RANGE)), float(rng.uniform(-math.pi, math.pi)))
        q = random_configuration(limits, rng)
        world.set_base(*base)
        world.set_joints(q)
        ours = world.in_collision(self_collision=False, objects=False)
        theirs, dmin, pairs = coal_check(coal, pin, setup, base, q)
        ours_hits += ours
        coal_hits += theirs
        if not theirs:
            near.append(dmin)
        if ours == theirs:
            agree += 1
        else:
            ours_pairs = [(a[1], b[1]) for a, b in world.collisions(self_collision=False, objects=False)]
            disagreements.append((k, ours, theirs, dmin, ours_pairs, pairs))
    print(f"\ncollision vs coal: {agree}/{N_CONFIGS} agree ({100.0 * agree / N_CONFIGS:.2f}%); prospect {ours_hits} collide, coal {coal_hits}")
    near_mm = np.array(near) * 1e3
    print(f"  free configurations: {np.sum(near_mm < 10)} within 10 mm of the kitchen, {np.sum(near_mm < 1)} within 1 mm, closest {near_mm.min():.3f} mm")
    for k, ours, theirs, dmin, ours_pairs, pairs in disagreements:
        print(f"  configuration {k}: prospect {ours}, coal {theirs}, coal's smallest distance {dmin:.3e} m; prospect pairs {ours_pairs}, coal pairs {pairs}")
    assert 0.3 <= coal_hits / N_CONFIGS <= 0.7, "the sampling should make about half the configurations collide"
    assert agree / N_CONFIGS >= AGREEMENT


def test_named_pairs_and_forks(setup: dict[str, Any], real_pr2: prospect.Robot) -> None:
    world = setup["world"]
    world.set_joints({n: 0.0 for n in real_pr2.variable_names})
    world.set_base(0.0, 0.0, 0.0)
    assert not world.in_collision(self_collision=False)
    fork = world.fork()
    fork.set_base(1.2, 0.0, 0.0)  # the base's front (x + 0.33) inside the east counter (x >= 1.3)
    pairs = fork.collisions(self_collision=False)
    assert (("robot", "base_link"), ("environment", "counter_east")) in pairs
    assert world.base == (0.0, 0.0, 0.0) and not world.in_collision(self_collision=False)
    with pytest.raises(prospect.KinematicsError, match="unknown joint"):
        world.set_joints({"no_such_joint": 1.0})


@pytest.mark.parametrize("yaw", [0.0, 0.4])
def test_near_contact_agrees_with_coal(coal: Any, pin: Any, setup: dict[str, Any], real_pr2: prospect.Robot, yaw: float) -> None:
    """The touching convention near contact: the PR2 (arms parked) facing
    the east counter with heading yaw (0: a face of the base hull meets the
    counter's face; 0.4: a corner does), moved along x through contact in
    steps of 25 µm from 1 mm apart to 1 mm deep.

    Found: prospect never misses a contact 25 µm deep or more, and agrees
    with coal wherever the gap is 0.5 mm or more. At a face contact it
    agrees to the micrometre; at a corner it may report contact for gaps up
    to about 0.3 mm (the safe side), and its answer flickers there; the
    largest such gap is printed. The cause is in prospect-world (parry's
    f32 GJK intersection test on a hull), not in the bindings."""
    from conftest import PR2_TOML

    park = prospect.Robot.load(PR2_TOML).default_configuration
    world = setup["world"]
    world.set_joints(park)

    def coal_answer(x: float) -> tuple[bool, float]:
        hit, dmin, _ = coal_check(coal, pin, setup, (x, 0.3, yaw), park)
        return hit, dmin

    # Contact: coal's answer switches at x0 (bisection; free at 0.5 m, inside at 1.2 m).
    lo, hi = 0.5, 1.2
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        if coal_answer(mid)[0]:
            hi = mid
        else:
            lo = mid
    x0 = hi
    false_positive_gap, disagreements = 0.0, []
    for step in range(-40, 41):
        x = x0 + step * 25e-6
        theirs, gap = coal_answer(x)
        world.set_base(x, 0.3, yaw)
        ours = world.in_collision(self_collision=False, objects=False)
        # At step 0 the depth is below a nanometre, under f32 resolution.
        if step > 0:
            assert not (theirs and not ours), f"prospect misses a contact {step * 25} µm deep"
        if ours and not theirs:
            false_positive_gap = max(false_positive_gap, gap)
            disagreements.append((x, gap))
    print(f"\nnear contact, yaw {yaw}: contact at base x = {x0:.6f}; prospect reports contact for {len(disagreements)}/81 positions where coal does not, at gaps up to {false_positive_gap * 1e3:.3f} mm")
    assert false_positive_gap < 0.5e-3


def penetration(coal: Any, pin: Any, s: dict[str, Any], base: tuple[float, float, float], q: dict[str, float]) -> float:
    """The largest penetration depth among the colliding pairs (coal)."""
    model, data = s["model"], s["data"]
    pin.framesForwardKinematics(model, data, pin_configuration(pin, model, all_joint_values(q, s["joints"])))
    t_base = planar(*base)
    depth = 0.0
    for g in s["robot"]:
        tf = transform(coal, t_base @ data.oMf[model.getFrameId(g.link, pin.BODY)].homogeneous @ g.local)
        for box, tb in s["kitchen"]:
            req, res = coal.CollisionRequest(), coal.CollisionResult()
            req.enable_contact = True
            if coal.collide(g.shape, tf, box.shape, tb, req, res):
                depth = max(depth, max(abs(c.penetration_depth) for c in res.getContacts()))
    return depth

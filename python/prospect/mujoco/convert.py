"""Conversion of a prospect scene into one MuJoCo model (MJCF text, compiled).

What becomes what:

* the environment URDF: every link's collision shapes become static geoms of
  the world body, at the link's pose (boxes stay boxes, cylinders and
  spheres stay themselves, a mesh becomes a mesh geom, which MuJoCo collides
  as its convex hull); joints of the environment are taken at zero;
* each object URDF: one free body at the object's pose in the scene, with
  the URDF's mass and inertia and the friction below;
* the robot URDF (the one prospect's belief uses): a body tree with hinge and
  slide joints, URDF limits as joint ranges, mimic joints as joint equality
  constraints, and a position actuator on every joint the robot description
  names (torso, arm joints, head pan/tilt, each gripper's driven joint). Its
  root sits on three planar joints (`base_x`, `base_y` slides and `base_yaw`
  hinge) with position actuators: the base drives under control. Links
  without an inertial get masses from their shapes at `ROBOT_DENSITY`; every
  robot body is gravity compensated (`gravcomp`), as the PR2's
  counterbalanced arms are.

Anything that cannot be converted raises `ConversionError` naming the file
and the element.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

try:  # Python >= 3.11
    import tomllib
except ImportError:  # pragma: no cover
    import tomli as tomllib  # type: ignore[no-redef,import-not-found]

#: Density (kg/m^3) of robot links whose URDF gives no inertial.
ROBOT_DENSITY = 400.0
#: Sliding, torsional and rolling friction of objects (and of the fingers).
OBJECT_FRICTION = (1.0, 0.01, 0.0001)
#: Collision bits: the environment, the robot, the objects.
#: The base's links (rigid with the root) collide with objects only: there is
#: no path planner, and the belief checks the base's goals.
ENV_BIT, ROBOT_BIT, OBJECT_BIT, BASE_BIT = 1, 2, 4, 8


class ConversionError(ValueError):
    """A scene that cannot be converted: `file` and `element` say where."""

    def __init__(self, file: str, element: str, message: str) -> None:
        super().__init__(f"{file}: {element}: {message}")
        self.file = file
        self.element = element


def _floats(text: Optional[str], n: int, file: str, element: str, default: Sequence[float]) -> List[float]:
    if text is None:
        return list(default)
    try:
        v = [float(x) for x in text.split()]
    except ValueError:
        raise ConversionError(file, element, f"expected {n} numbers, got {text!r}") from None
    if len(v) != n or not all(math.isfinite(x) for x in v):
        raise ConversionError(file, element, f"expected {n} finite numbers, got {text!r}")
    return v


def rpy_quat(rpy: Sequence[float]) -> np.ndarray:
    """The quaternion (w, x, y, z) of URDF roll-pitch-yaw (R = Rz Ry Rx)."""
    r, p, y = (0.5 * a for a in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ]
    )


def matrix_quat(m: np.ndarray) -> np.ndarray:
    """The quaternion (w, x, y, z) of a rotation matrix."""
    t = m[0, 0] + m[1, 1] + m[2, 2]
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    arr = np.array(q)
    return arr / np.linalg.norm(arr)


def quat_matrix(q: Any) -> np.ndarray:
    """The rotation matrix of a quaternion (w, x, y, z)."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _origin(el: Optional[ET.Element], file: str, where: str) -> np.ndarray:
    """The 4x4 transform of a URDF <origin> (identity when absent)."""
    t = np.eye(4)
    if el is None:
        return t
    xyz = _floats(el.get("xyz"), 3, file, f"{where} <origin xyz>", (0, 0, 0))
    rpy = _floats(el.get("rpy"), 3, file, f"{where} <origin rpy>", (0, 0, 0))
    t[:3, :3] = quat_matrix(rpy_quat(rpy))
    t[:3, 3] = xyz
    return t


def _fmt(v: Any) -> str:
    return " ".join(f"{float(x):.9g}" for x in v)


def _pose_attrs(t: np.ndarray) -> Dict[str, str]:
    return {"pos": _fmt(t[:3, 3]), "quat": _fmt(matrix_quat(t[:3, :3]))}


@dataclass
class _Assets:
    """Mesh assets of the model, one per (file, scale)."""

    meshes: Dict[Tuple[str, str], str] = field(default_factory=dict)

    def mesh(self, path: str, scale: str) -> str:
        key = (path, scale)
        if key not in self.meshes:
            self.meshes[key] = f"mesh{len(self.meshes)}"
        return self.meshes[key]


def _resolve_mesh(filename: str, urdf: Path, package_dirs: Sequence[Path]) -> Optional[Path]:
    if filename.startswith("package://"):
        rest = filename[len("package://"):]
        for d in package_dirs:
            for candidate in (d / rest, d / rest.split("/", 1)[-1]):
                if candidate.is_file():
                    return candidate
        return None
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    p = Path(filename)
    if not p.is_absolute():
        p = urdf.parent / p
    return p if p.is_file() else None


def _geoms(
    link: ET.Element,
    urdf: Path,
    assets: _Assets,
    package_dirs: Sequence[Path],
    frame: np.ndarray,
    attrs: Dict[str, str],
) -> List[ET.Element]:
    """MJCF geoms of a URDF link's collision elements, in `frame`."""
    file = str(urdf)
    name = link.get("name", "?")
    out = []
    for i, col in enumerate(link.findall("collision")):
        where = f'<link name="{name}"> <collision> {i}'
        t = frame @ _origin(col.find("origin"), file, where)
        geo = col.find("geometry")
        shape = None if geo is None or len(geo) == 0 else geo[0]
        if shape is None:
            raise ConversionError(file, where, "has no <geometry>")
        g = ET.Element("geom", {"name": f"{name}#{i}", **_pose_attrs(t), **attrs})
        if shape.tag == "box":
            size = _floats(shape.get("size"), 3, file, f"{where} <box size>", ())
            g.set("type", "box")
            g.set("size", _fmt([s / 2 for s in size]))
        elif shape.tag == "cylinder":
            r = _floats(shape.get("radius"), 1, file, f"{where} <cylinder radius>", ())[0]
            h = _floats(shape.get("length"), 1, file, f"{where} <cylinder length>", ())[0]
            g.set("type", "cylinder")
            g.set("size", _fmt([r, h / 2]))
        elif shape.tag == "sphere":
            r = _floats(shape.get("radius"), 1, file, f"{where} <sphere radius>", ())[0]
            g.set("type", "sphere")
            g.set("size", _fmt([r]))
        elif shape.tag == "mesh":
            filename = shape.get("filename", "")
            path = _resolve_mesh(filename, urdf, package_dirs)
            if path is None:
                raise ConversionError(file, f'{where} <mesh filename="{filename}">', "the mesh file does not exist")
            scale = _fmt(_floats(shape.get("scale"), 3, file, f"{where} <mesh scale>", (1, 1, 1)))
            g.set("type", "mesh")
            g.set("mesh", assets.mesh(str(path), scale))
            g.set("_source", f'{where} <mesh filename="{filename}">')
        else:
            raise ConversionError(file, f"{where} <{shape.tag}>", "unsupported geometry")
        if any(float(s) <= 0 for s in g.get("size", "1").split()):
            raise ConversionError(file, f"{where} <{shape.tag}>", "sizes must be positive")
        out.append(g)
    return out


def _parse(urdf: Path) -> ET.Element:
    try:
        root = ET.parse(urdf).getroot()
    except OSError as e:
        raise ConversionError(str(urdf), "file", f"cannot be read: {e.strerror or e}") from None
    except ET.ParseError as e:
        raise ConversionError(str(urdf), "file", f"not XML: {e}") from None
    if root.tag != "robot":
        raise ConversionError(str(urdf), f"<{root.tag}>", "the root element must be <robot>")
    return root


@dataclass
class _Tree:
    links: Dict[str, ET.Element]
    children: Dict[str, List[ET.Element]]
    root: str


def _tree(robot: ET.Element, file: str) -> _Tree:
    links = {}
    for link in robot.findall("link"):
        n = link.get("name")
        if not n:
            raise ConversionError(file, "<link>", "has no name")
        links[n] = link
    if not links:
        raise ConversionError(file, "<robot>", "has no <link>")
    children: Dict[str, List[ET.Element]] = {n: [] for n in links}
    has_parent = set()
    for j in robot.findall("joint"):
        jn = j.get("name", "?")
        p, c = j.find("parent"), j.find("child")
        pl = None if p is None else p.get("link")
        cl = None if c is None else c.get("link")
        if pl not in links or cl not in links:
            raise ConversionError(file, f'<joint name="{jn}">', f"parent {pl!r} or child {cl!r} is not a link")
        children[pl].append(j)
        has_parent.add(cl)
    roots = [n for n in links if n not in has_parent]
    if len(roots) != 1:
        raise ConversionError(file, "<robot>", f"expected one root link, found {roots}")
    return _Tree(links, children, roots[0])


def _parent_of(joint: ET.Element) -> str:
    p = joint.find("parent")
    return "" if p is None else str(p.get("link"))


def _inertial(link: ET.Element, file: str) -> Optional[ET.Element]:
    el = link.find("inertial")
    if el is None:
        return None
    name = link.get("name", "?")
    where = f'<link name="{name}"> <inertial>'
    t = _origin(el.find("origin"), file, where)
    m = el.find("mass")
    mass = _floats(None if m is None else m.get("value"), 1, file, f"{where} <mass>", ())[0]
    if mass <= 0:
        raise ConversionError(file, f"{where} <mass>", "must be positive")
    i = el.find("inertia")
    keys = ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"]
    vals = [float(i.get(k, "0")) if i is not None else 0.0 for k in keys]
    if vals[0] <= 0 or vals[1] <= 0 or vals[2] <= 0:
        vals = [mass * 1e-4, mass * 1e-4, mass * 1e-4, 0, 0, 0]
    ixx, iyy, izz, ixy, ixz, iyz = vals
    full = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    r = t[:3, :3]
    w = r @ full @ r.T
    return ET.Element(
        "inertial",
        {
            "pos": _fmt(t[:3, 3]),
            "mass": _fmt([mass]),
            "fullinertia": _fmt([w[0, 0], w[1, 1], w[2, 2], w[0, 1], w[0, 2], w[1, 2]]),
        },
    )


@dataclass
class RobotInfo:
    """What the backend needs to know of the converted robot."""

    #: Actuated joints, by name: (actuator name, lower, upper, velocity limit).
    actuated: Dict[str, Tuple[str, float, float, float]]
    #: Arm name -> dict with joints, tool (link), palm link, finger links (two groups), gripper joint,
    #: opening range and joint range.
    arms: Dict[str, Dict[str, Any]]
    torso: Optional[str]
    camera: Dict[str, Any]
    base_link: str
    #: Every robot body name.
    bodies: List[str]


def _robot_body(
    tree: _Tree,
    link_name: str,
    urdf: Path,
    assets: _Assets,
    package_dirs: Sequence[Path],
    joint: Optional[ET.Element],
    equalities: List[ET.Element],
    limits: Dict[str, Tuple[float, float, float, float]],
    bodies: List[str],
    base_fixed: Dict[str, bool],
) -> ET.Element:
    file = str(urdf)
    link = tree.links[link_name]
    body = ET.Element("body", {"name": link_name, "gravcomp": "1"})
    if joint is not None:
        body.attrib.update(_pose_attrs(_origin(joint.find("origin"), file, f'<joint name="{joint.get("name")}">')))
        jtype = joint.get("type", "")
        jn = joint.get("name", "?")
        where = f'<joint name="{jn}">'
        if jtype in ("revolute", "continuous", "prismatic"):
            ax = joint.find("axis")
            axis = _floats(None if ax is None else ax.get("xyz"), 3, file, f"{where} <axis>", (1, 0, 0))
            if np.linalg.norm(axis) < 1e-9:
                raise ConversionError(file, f"{where} <axis>", "is zero")
            j = ET.SubElement(
                body,
                "joint",
                {"name": jn, "type": "slide" if jtype == "prismatic" else "hinge", "axis": _fmt(axis)},
            )
            lim = joint.find("limit")
            lo, hi = -math.inf, math.inf
            vel, effort = 1.0, 100.0
            if lim is not None:
                vel = float(lim.get("velocity", "1.0")) or 1.0
                effort = float(lim.get("effort", "100.0")) or 100.0
                if jtype != "continuous" and lim.get("lower") is not None and lim.get("upper") is not None:
                    lo, hi = float(lim.get("lower", "0")), float(lim.get("upper", "0"))
                    if hi > lo and joint.find("mimic") is None:  # a follower's limits are its leader's
                        j.set("range", _fmt([lo, hi]))
                        j.set("limited", "true")
            j.set("damping", "0.5" if jtype != "prismatic" else "50")
            j.set("armature", "0.05")
            limits[jn] = (lo, hi, vel, effort)
            mimic = joint.find("mimic")
            if mimic is not None:
                leader = mimic.get("joint")
                mult = float(mimic.get("multiplier", "1"))
                off = float(mimic.get("offset", "0"))
                equalities.append(
                    ET.Element(
                        "joint",
                        {"joint1": jn, "joint2": str(leader), "polycoef": _fmt([off, mult, 0, 0, 0])},
                    )
                )
        elif jtype != "fixed":
            raise ConversionError(file, where, f"joint type {jtype!r} cannot be converted")
    bodies.append(link_name)
    inertial = _inertial(link, file)
    on_base = joint is None or (joint.get("type") == "fixed" and base_fixed.get(_parent_of(joint), False))
    base_fixed[link_name] = on_base
    geoms = _geoms(
        link,
        urdf,
        assets,
        package_dirs,
        np.eye(4),
        {
            "contype": str(BASE_BIT if on_base else ROBOT_BIT),
            "conaffinity": str(OBJECT_BIT if on_base else ENV_BIT | OBJECT_BIT),
            "density": _fmt([ROBOT_DENSITY]),
            "friction": _fmt(OBJECT_FRICTION),
            "condim": "4",
            "rgba": "0.7 0.7 0.75 1",
        },
    )
    if inertial is not None:
        body.append(inertial)
    elif not geoms:
        body.append(ET.Element("inertial", {"pos": "0 0 0", "mass": "0.01", "diaginertia": "1e-5 1e-5 1e-5"}))
    for g in geoms:
        body.append(g)
    for child_joint in tree.children[link_name]:
        c = child_joint.find("child")
        assert c is not None
        body.append(
            _robot_body(
                tree, str(c.get("link")), urdf, assets, package_dirs, child_joint, equalities, limits, bodies, base_fixed
            )
        )
    return body


def _static_env(
    tree: _Tree, urdf: Path, assets: _Assets, package_dirs: Sequence[Path], world: ET.Element, bodies: Dict[str, str]
) -> None:
    """Every link of the environment as static geoms of the world body."""
    file = str(urdf)

    def walk(link: str, t: np.ndarray) -> None:
        for g in _geoms(
            tree.links[link],
            urdf,
            assets,
            package_dirs,
            t,
            {
                "contype": str(ENV_BIT),
                "conaffinity": str(ROBOT_BIT | OBJECT_BIT),
                "friction": _fmt(OBJECT_FRICTION),
                "condim": "4",
                "rgba": "0.8 0.75 0.65 1",
            },
        ):
            bodies[g.get("name", "")] = link
            world.append(g)
        for j in tree.children[link]:
            c = j.find("child")
            assert c is not None
            walk(str(c.get("link")), t @ _origin(j.find("origin"), file, f'<joint name="{j.get("name")}">'))

    walk(tree.root, np.eye(4))


def _object_body(name: str, urdf: Path, pose: np.ndarray, assets: _Assets) -> ET.Element:
    file = str(urdf)
    tree = _tree(_parse(urdf), file)
    body = ET.Element("body", {"name": name, **_pose_attrs(pose)})
    ET.SubElement(body, "freejoint", {"name": f"{name}:free"})
    inertial = _inertial(tree.links[tree.root], file)
    if inertial is None:
        raise ConversionError(file, f'<link name="{tree.root}">', "an object needs an <inertial> with its mass")
    body.append(inertial)
    n_geoms = 0

    def walk(link: str, t: np.ndarray) -> None:
        nonlocal n_geoms
        for g in _geoms(
            tree.links[link],
            urdf,
            assets,
            [],
            t,
            {
                "contype": str(OBJECT_BIT),
                "conaffinity": str(ENV_BIT | ROBOT_BIT | OBJECT_BIT | BASE_BIT),
                "friction": _fmt(OBJECT_FRICTION),
                "condim": "4",
                "rgba": "0.3 0.5 0.8 1",
            },
        ):
            g.set("name", f"{name}/{g.get('name')}")
            body.append(g)
            n_geoms += 1
        for j in tree.children[link]:
            c = j.find("child")
            assert c is not None
            walk(str(c.get("link")), t @ _origin(j.find("origin"), file, f'<joint name="{j.get("name")}">'))

    walk(tree.root, np.eye(4))
    if n_geoms == 0:
        raise ConversionError(file, "<robot>", "an object needs at least one <collision> shape")
    return body


def _pose_matrix(pose: Any, file: str, element: str) -> np.ndarray:
    if not isinstance(pose, dict):
        raise ConversionError(file, element, "expected { xyz = [...], rpy = [...] }")
    t = np.eye(4)
    try:
        xyz = [float(v) for v in pose.get("xyz", [0, 0, 0])]
        rpy = [float(v) for v in pose.get("rpy", [0, 0, 0])]
    except (TypeError, ValueError):
        raise ConversionError(file, element, "xyz and rpy must be numbers") from None
    if len(xyz) != 3 or len(rpy) != 3:
        raise ConversionError(file, element, "xyz and rpy need 3 numbers each")
    t[:3, :3] = quat_matrix(rpy_quat(rpy))
    t[:3, 3] = xyz
    return t


@dataclass
class ConvertedScene:
    """A scene converted to MuJoCo: the compiled model and what names mean."""

    model: Any
    scene_file: Path
    scene: Dict[str, Any]
    robot_toml: Dict[str, Any]
    robot: RobotInfo
    #: Object name -> type.
    objects: Dict[str, str]
    #: Object name -> initial 4x4 pose.
    initial_poses: Dict[str, np.ndarray]
    #: Geom name of the environment -> its URDF link.
    env_geoms: Dict[str, str]
    base: Tuple[float, float, float]
    xml: str


def _load_toml(path: Path) -> Dict[str, Any]:
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except OSError as e:
        raise ConversionError(str(path), "file", f"cannot be read: {e.strerror or e}") from None
    except tomllib.TOMLDecodeError as e:
        raise ConversionError(str(path), "file", f"not TOML: {e}") from None


def convert(scene_file: "os.PathLike[str] | str", package_dirs: Sequence["os.PathLike[str] | str"] = ()) -> ConvertedScene:
    """Converts the scene file `scene_file` (a prospect scene TOML) into a
    compiled MuJoCo model: `ConversionError` names the file and element
    that cannot be converted."""
    import mujoco

    scene_path = Path(scene_file)
    scene = _load_toml(scene_path)
    sfile = str(scene_path)
    here = scene_path.parent
    if "environment" not in scene:
        raise ConversionError(sfile, "environment", "missing")
    robot_section = scene.get("robot")
    if not isinstance(robot_section, dict) or "description" not in robot_section:
        raise ConversionError(sfile, "[robot] description", "missing")
    desc_path = here / str(robot_section["description"])
    desc = _load_toml(desc_path)
    if "urdf" not in desc:
        raise ConversionError(str(desc_path), "urdf", "missing")
    robot_urdf = desc_path.parent / str(desc["urdf"])
    pkgs = [Path(p) for p in package_dirs]
    pkgs += [desc_path.parent / str(p) for p in desc.get("package_paths", [])]
    if os.environ.get("PROSPECT_EXAMPLE_ROBOT_DATA"):
        pkgs.append(Path(os.environ["PROSPECT_EXAMPLE_ROBOT_DATA"]))

    assets = _Assets()
    mj = ET.Element("mujoco", {"model": str(scene.get("name", "scene"))})
    ET.SubElement(mj, "compiler", {"angle": "radian", "inertiafromgeom": "auto", "balanceinertia": "true", "boundmass": "0.001", "boundinertia": "1e-6"})
    ET.SubElement(
        mj,
        "option",
        {"timestep": "0.004", "integrator": "implicitfast", "cone": "elliptic", "impratio": "10"},
    )
    asset_el = ET.SubElement(mj, "asset")
    world = ET.SubElement(mj, "worldbody")
    ET.SubElement(
        world,
        "geom",
        {"name": "floor", "type": "plane", "size": "20 20 0.1", "contype": str(ENV_BIT), "conaffinity": str(ROBOT_BIT | OBJECT_BIT)},
    )
    env_urdf = here / str(scene["environment"])
    env_geoms: Dict[str, str] = {"floor": "floor"}
    env_tree = _tree(_parse(env_urdf), str(env_urdf))
    _static_env(env_tree, env_urdf, assets, pkgs, world, env_geoms)

    objects: Dict[str, str] = {}
    poses: Dict[str, np.ndarray] = {}
    for k, o in enumerate(scene.get("objects", [])):
        where = f"[[objects]] {k}"
        if not isinstance(o, dict) or "name" not in o or "model" not in o:
            raise ConversionError(sfile, where, "needs name and model")
        name = str(o["name"])
        pose = _pose_matrix(o.get("pose", {}), sfile, f"{where} ({name}) pose")
        world.append(_object_body(name, here / str(o["model"]), pose, assets))
        objects[name] = str(o.get("type", name))
        poses[name] = pose

    # The robot on its planar base.
    robot_tree = _tree(_parse(robot_urdf), str(robot_urdf))
    equalities: List[ET.Element] = []
    limits: Dict[str, Tuple[float, float, float, float]] = {}
    bodies: List[str] = []
    root = _robot_body(robot_tree, robot_tree.root, robot_urdf, assets, pkgs, None, equalities, limits, bodies, {})
    base_cfg = robot_section.get("base", [0.0, 0.0, 0.0])
    try:
        bx, by, byaw = (float(v) for v in base_cfg)
    except (TypeError, ValueError):
        raise ConversionError(sfile, "[robot] base", "expected [x, y, yaw]") from None
    has_base = "base" in desc
    if has_base:
        # In the body's order x, y, then yaw (the pose is T(x, y) Rz(yaw)).
        for jn, jt, axis in (("base_yaw", "hinge", "0 0 1"), ("base_y", "slide", "0 1 0"), ("base_x", "slide", "1 0 0")):
            root.insert(0, ET.Element("joint", {"name": jn, "type": jt, "axis": axis, "damping": "200", "armature": "10"}))
    else:
        root.set("pos", _fmt([bx, by, 0.0]))
        root.set("quat", _fmt(matrix_quat(quat_matrix(rpy_quat([0, 0, byaw])))))
    world.append(root)

    # Actuated joints: those the description names.
    actuated_names: List[str] = []
    torso = desc.get("torso", {}).get("joint") if isinstance(desc.get("torso"), dict) else None
    if torso:
        actuated_names.append(str(torso))
    arms: Dict[str, Dict[str, Any]] = {}
    for arm_desc in desc.get("arms", []):
        a = arm_desc
        arm_name = str(a.get("name"))
        joints = [str(j) for j in a.get("joints", [])]
        actuated_names += joints
        g = a.get("gripper", {}) or {}
        gj = [str(j) for j in g.get("joints", [])]
        actuated_names += gj[:1]
        links = [str(x) for x in g.get("links", [])]
        arms[arm_name] = {
            "joints": joints,
            "tool": str(a.get("tool_frame")),
            "root": str(a.get("root")),
            "park": [float(v) for v in a.get("park", [])],
            "gripper_joint": gj[0] if gj else None,
            "opening": tuple(float(v) for v in g.get("opening", [0.0, 0.09])),
            "joint_range": tuple(float(v) for v in g.get("joint_range", [0.0, 0.5])),
            "palm": links[0] if links else None,
            "fingers": links[1:],
        }
    cam = desc.get("camera", {}) or {}
    for key in ("pan_joint", "tilt_joint"):
        if cam.get(key):
            actuated_names.append(str(cam[key]))
    actuator = ET.SubElement(mj, "actuator")
    actuated: Dict[str, Tuple[str, float, float, float]] = {}
    desc_file = str(desc_path)
    for jn in actuated_names:
        if jn not in limits:
            raise ConversionError(desc_file, f"joint {jn!r}", f"is not a movable joint of {robot_urdf}")
        lo, hi, vel, effort = limits[jn]
        is_finger = any(jn == arms[a]["gripper_joint"] for a in arms)
        kp = "3000" if jn == torso else ("20" if is_finger else "1000")
        force = min(effort, 2000.0) if jn == torso else (min(effort, 5.0) if is_finger else max(effort, 30.0))
        attrs = {"name": f"act:{jn}", "joint": jn, "kp": kp, "dampratio": "1", "forcerange": _fmt([-force, force])}
        if math.isfinite(lo) and math.isfinite(hi):
            attrs["ctrlrange"] = _fmt([lo, hi])
        ET.SubElement(actuator, "position", attrs)
        actuated[jn] = (f"act:{jn}", lo, hi, vel)
    if not actuated:
        raise ConversionError(desc_file, "arms, torso, camera", "name no movable joint to actuate")
    if has_base:
        for jn, kp in (("base_x", "20000"), ("base_y", "20000"), ("base_yaw", "8000")):
            ET.SubElement(actuator, "position", {"name": f"act:{jn}", "joint": jn, "kp": kp, "dampratio": "1", "forcerange": "-3000 3000"})
    if equalities:
        eq = ET.SubElement(mj, "equality")
        for e in equalities:
            e.set("solref", "0.005 1")
            eq.append(e)
    else:
        eq = ET.SubElement(mj, "equality")
    # One weld per arm and object for the grasp assist, off until a grasp holds.
    for arm_name, a in arms.items():
        if a["palm"] is None:
            continue
        for o in objects:
            ET.SubElement(eq, "weld", {"name": f"grasp:{arm_name}:{o}", "body1": a["palm"], "body2": o, "active": "false", "solref": "0.01 1"})
    # Self-contacts are off (contype/conaffinity); the robot does not collide with itself.
    for (path, scale), mname in assets.meshes.items():
        ET.SubElement(asset_el, "mesh", {"name": mname, "file": path, "scale": scale})

    sources = {}
    for g in mj.iter("geom"):
        src = g.attrib.pop("_source", None)
        if src is not None:
            sources[g.get("mesh")] = src
    xml = ET.tostring(mj, encoding="unicode")
    try:
        model = mujoco.MjModel.from_xml_string(xml)
    except ValueError as e:
        text = str(e)
        for (path, _), mname in assets.meshes.items():
            if mname in text or path in text:
                raise ConversionError(path, sources.get(mname, "mesh"), f"MuJoCo cannot read it: {text.strip()}") from None
        raise ConversionError(sfile, "scene", f"MuJoCo cannot compile the converted scene: {text.strip()}") from None
    info = RobotInfo(
        actuated=actuated,
        arms=arms,
        torso=str(torso) if torso else None,
        camera=dict(cam),
        base_link=str(desc.get("base", {}).get("link", robot_tree.root)) if has_base else robot_tree.root,
        bodies=bodies,
    )
    return ConvertedScene(
        model=model,
        scene_file=scene_path,
        scene=scene,
        robot_toml=desc,
        robot=info,
        objects=objects,
        initial_poses=poses,
        env_geoms=env_geoms,
        base=(bx, by, byaw) if has_base else (0.0, 0.0, 0.0),
        xml=xml,
    )

"""The libraries compared with prospect, set up on the same robot and kitchen:
example-robot-data's real PR2 (its collision meshes as convex hulls) and
assets/kitchen/boxes12.urdf.

Each peer is used through its own Python API the way its documentation
shows; nothing here re-implements a peer's kinematics or collision
detection. The one algorithm written here is the IK loop for Pinocchio,
which ships kinematics but no IK solver: it is Pinocchio's documented CLIK
(log6 error, damped least squares, `integrate`), clamped to the limits and
restarted from the shared restart configurations, the same loop as the C++
program (native.cpp)."""

from __future__ import annotations

import contextlib
import math
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator, Optional

import numpy as np

ROOT_LINK = "torso_lift_link"
TOOL_LINK = "r_gripper_tool_frame"


# ---------------------------------------------------------------- the URDF


@dataclass
class UrdfJoint:
    name: str
    kind: str
    parent: str
    child: str
    mimic: Optional[tuple[str, float, float]]


def urdf_joints(path: Path) -> dict[str, UrdfJoint]:
    """Every joint of a URDF, read with xml.etree (not by any library compared)."""
    out = {}
    for j in ET.parse(path).getroot().findall("joint"):
        m = j.find("mimic")
        mimic = None
        if m is not None:
            mimic = (m.attrib["joint"], float(m.attrib.get("multiplier", 1.0)), float(m.attrib.get("offset", 0.0)))
        out[j.attrib["name"]] = UrdfJoint(j.attrib["name"], j.attrib["type"], j.find("parent").attrib["link"], j.find("child").attrib["link"], mimic)
    return out


def all_joint_values(q: dict[str, float], joints: dict[str, UrdfJoint]) -> dict[str, float]:
    """Every movable joint's value: masters as given (0 if not), mimics by their rule."""
    out: dict[str, float] = {}

    def value(name: str) -> float:
        if name not in out:
            j = joints[name]
            if j.mimic is None:
                out[name] = q.get(name, 0.0)
            else:
                master, mult, off = j.mimic
                out[name] = mult * value(master) + off
        return out[name]

    for name, j in joints.items():
        if j.kind != "fixed":
            value(name)
    return out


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
class Box:
    name: str
    size: tuple[float, float, float]
    pose: np.ndarray


def kitchen_boxes(path: Path) -> list[Box]:
    """The boxes of a fixed-base kitchen URDF whose links hang off its root by
    fixed joints (boxes12.urdf): each box's size and world pose."""
    root = ET.parse(path).getroot()
    parent_pose = {j.find("child").attrib["link"]: origin(j.find("origin")) for j in root.findall("joint")}
    out = []
    for link in root.findall("link"):
        for c in link.findall("collision"):
            g = c.find("geometry")[0]
            assert g.tag == "box", f"{path}: only boxes are supported, found {g.tag}"
            size = tuple(float(v) for v in g.attrib["size"].split())
            pose = parent_pose.get(link.attrib["name"], np.eye(4)) @ origin(c.find("origin"))
            out.append(Box(link.attrib["name"], size, pose))  # type: ignore[arg-type]
    return out


def planar(x: float, y: float, yaw: float) -> np.ndarray:
    t = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    t[:2, :2] = [[c, -s], [s, c]]
    t[:2, 3] = (x, y)
    return t


def rotation_angle(r: np.ndarray) -> float:
    c = (np.trace(r) - 1.0) / 2.0
    return float(math.acos(max(-1.0, min(1.0, c))))


# ---------------------------------------------------------------- Pinocchio


@dataclass
class Pin:
    """Pinocchio's models of the real PR2: the whole robot with a fixed base
    (FK of all links), the reduced right arm (every joint but the arm's locked
    at zero: tool FK, Jacobian, IK), and the whole robot on a planar root joint
    with its collision meshes as convex hulls and the kitchen's boxes (the
    collision check through coal's broad phase)."""

    pin: Any
    model: Any
    data: Any
    arm: Any
    arm_data: Any
    arm_tool: int
    root_in_world: np.ndarray
    planar_model: Any
    planar_data: Any
    geom_model: Any
    geom_data: Any
    broadphase: Any
    joints: dict[str, UrdfJoint]
    arm_joints: list[str]
    arm_slots: list[tuple[int, int]]  # (idx_q, nq) of each arm joint in the reduced model

    def arm_q(self, q7: np.ndarray) -> np.ndarray:
        """The reduced model's configuration of 7 joint angles (its continuous
        joints take cos, sin)."""
        out = np.empty(self.arm.nq)
        for v, (i, nq) in zip(q7, self.arm_slots):
            if nq == 1:
                out[i] = v
            else:
                out[i], out[i + 1] = math.cos(v), math.sin(v)
        return out

    def arm_angles(self, q: np.ndarray) -> np.ndarray:
        """The 7 joint angles of a reduced-model configuration."""
        return np.array([q[i] if nq == 1 else math.atan2(q[i + 1], q[i]) for i, nq in self.arm_slots])

    def arm_bounds(self, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The limits in the reduced model's configuration space (cos, sin unbounded)."""
        lq, hq = np.full(self.arm.nq, -np.inf), np.full(self.arm.nq, np.inf)
        for a, b, (i, nq) in zip(lo, hi, self.arm_slots):
            if nq == 1:
                lq[i], hq[i] = a, b
        return lq, hq

    def q_fixed(self, values: dict[str, float]) -> np.ndarray:
        """A configuration vector of the fixed-base model (continuous joints as cos, sin)."""
        return _pin_q(self.pin, self.model, all_joint_values(values, self.joints), offset=0)

    def q_planar(self, base: tuple[float, float, float], values: dict[str, float]) -> np.ndarray:
        q = _pin_q(self.pin, self.planar_model, all_joint_values(values, self.joints), offset=1)
        x, y, yaw = base
        q[0:4] = (x, y, math.cos(yaw), math.sin(yaw))
        return q

    def tool_in_root(self, angles: np.ndarray) -> np.ndarray:
        """The tool frame in the chain root's frame for 7 joint angles, by the reduced model (untimed checks)."""
        pin = self.pin
        pin.framesForwardKinematics(self.arm, self.arm_data, self.arm_q(angles))
        return np.linalg.solve(self.root_in_world, self.arm_data.oMf[self.arm_tool].homogeneous)


def _pin_q(pin: Any, model: Any, values: dict[str, float], offset: int) -> np.ndarray:
    q = pin.neutral(model)
    for jid in range(1 + offset, model.njoints):
        v = values.get(model.names[jid], 0.0)
        i, nq = model.idx_qs[jid], model.nqs[jid]
        if nq == 1:
            q[i] = v
        elif nq == 2:
            q[i], q[i + 1] = math.cos(v), math.sin(v)
        else:
            raise AssertionError(f"unexpected joint {model.names[jid]} with nq={nq}")
    return q


def setup_pin(urdf: Path, share: Path, boxes: list[Box], arm_joints: list[str]) -> Pin:
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf))
    lock = [model.getJointId(n) for n in model.names[1:] if n not in arm_joints]
    arm = pin.buildReducedModel(model, lock, pin.neutral(model))
    assert list(arm.names[1:]) == arm_joints, list(arm.names)
    slots = [(int(arm.idx_qs[j]), int(arm.nqs[j])) for j in range(1, arm.njoints)]
    arm_data = arm.createData()
    pin.framesForwardKinematics(arm, arm_data, pin.neutral(arm))
    root_in_world = arm_data.oMf[arm.getFrameId(ROOT_LINK)].homogeneous.copy()

    planar_model = pin.buildModelFromUrdf(str(urdf), pin.JointModelPlanar())
    geom_model = pin.buildGeomFromUrdf(planar_model, str(urdf), pin.COLLISION, package_dirs=[str(share)])
    n_robot = len(geom_model.geometryObjects)
    for g in geom_model.geometryObjects:
        # Meshes load as BVHs of triangles; the compared model is their convex hulls.
        if hasattr(g.geometry, "buildConvexHull"):
            g.geometry.buildConvexHull(False, "Qt")
            g.geometry = g.geometry.convex
    import coal

    for b in boxes:
        geom_model.addGeometryObject(pin.GeometryObject(b.name, 0, 0, pin.SE3(b.pose), coal.Box(*b.size)))
    for i in range(n_robot):
        for k in range(len(boxes)):
            geom_model.addCollisionPair(pin.CollisionPair(i, n_robot + k))
    geom_data = geom_model.createData()
    planar_data = planar_model.createData()
    broadphase = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(planar_model, geom_model, geom_data)
    return Pin(
        pin, model, model.createData(), arm, arm_data, arm.getFrameId(TOOL_LINK), root_in_world,
        planar_model, planar_data, geom_model, geom_data, broadphase, urdf_joints(urdf), arm_joints, slots,
    )


def pin_collides(p: Pin, q: np.ndarray) -> bool:
    """Robot against the kitchen: FK, geometry placements, coal's broad phase and
    narrow phase, in one Pinocchio call; stops at the first contact."""
    return bool(p.pin.computeCollisions(p.planar_model, p.planar_data, p.broadphase, q, True))


def robot_geometry_count(p: Pin, boxes: list[Box]) -> int:
    return len(p.geom_model.geometryObjects) - len(boxes)


@dataclass
class IkParams:
    """The budget and tolerances every IK solver gets."""

    position_tolerance: float
    orientation_tolerance: float
    iterations: int  # per attempt
    attempts: int  # the first from the start pose, then one per restart configuration
    damping: float  # lambda^2 of J^T (J J^T + lambda^2 I)^-1


def pin_clik(p: Pin, target_world: Any, q0: np.ndarray, restarts: np.ndarray, lo: np.ndarray, hi: np.ndarray, prm: IkParams) -> np.ndarray | None:
    """Pinocchio's documented CLIK on the reduced arm: body-frame log6 error,
    damped least squares with Jlog6, `integrate`, then clamped to the limits.
    `target_world` is a pin.SE3; q0, restarts, lo, hi are in the reduced
    model's configuration space (Pin.arm_q, Pin.arm_bounds). Returns the
    solution (in that space) or None."""
    pin = p.pin
    model, data, tool = p.arm, p.arm_data, p.arm_tool
    eye6 = prm.damping * np.eye(6)
    rot_tol = prm.orientation_tolerance
    pos_tol = prm.position_tolerance
    for attempt in range(prm.attempts):
        q = np.clip(q0 if attempt == 0 else restarts[attempt - 1], lo, hi)
        for _ in range(prm.iterations):
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacement(model, data, tool)
            now = data.oMf[tool]
            if np.linalg.norm(now.translation - target_world.translation) <= pos_tol and np.linalg.norm(pin.log3(now.rotation.T @ target_world.rotation)) <= rot_tol:
                return q
            imd = now.actInv(target_world)
            err = pin.log6(imd).vector
            j = pin.computeFrameJacobian(model, data, q, tool, pin.LOCAL)
            j = -pin.Jlog6(imd.inverse()) @ j
            v = -j.T @ np.linalg.solve(j @ j.T + eye6, err)
            q = np.clip(pin.integrate(model, q, v), lo, hi)
    return None


# ---------------------------------------------------------------- pybullet


@dataclass
class Bullet:
    """pybullet in DIRECT mode: the whole real PR2 (mimic joints set from
    their rules, since pybullet does not follow them) and the kitchen for FK
    of all links and the collision check; the right arm alone (every other
    joint made fixed in a copy of the URDF, like Pinocchio's reduced model)
    for tool FK, Jacobian and IK."""

    p: Any
    client: int
    robot: int
    kitchen: int
    link_index: dict[str, int]
    movable: list[int]  # joint indices of the whole robot that move
    movable_names: list[str]
    arm: int
    arm_indices: list[int]
    arm_tool: int
    arm_root_in_world: np.ndarray
    tmp: tempfile.TemporaryDirectory  # type: ignore[type-arg]
    joints: dict[str, UrdfJoint] = field(default_factory=dict)


def _bullet_links(p: Any, body: int, client: int) -> tuple[dict[str, int], list[int], list[str]]:
    links, movable, names = {p.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}, [], []
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        info = p.getJointInfo(body, j, physicsClientId=client)
        links[info[12].decode()] = j
        if info[2] != p.JOINT_FIXED:
            movable.append(j)
            names.append(info[1].decode())
    return links, movable, names


def setup_bullet(urdf: Path, share: Path, kitchen: Path, arm_joints: list[str]) -> Bullet:
    import pybullet as p

    client = p.connect(p.DIRECT)
    p.setAdditionalSearchPath(str(share), physicsClientId=client)
    # Copies of the URDFs with package:// resolved to files (pybullet's own
    # resolution of package:// depends on the working directory).
    tmp = tempfile.TemporaryDirectory(prefix="bench-peers-")
    text = urdf.read_text().replace("package://", str(share) + os.sep)
    whole = Path(tmp.name, "pr2.urdf")
    whole.write_text(text)
    tree = ET.ElementTree(ET.fromstring(text))
    for j in tree.getroot().findall("joint"):
        if j.attrib["name"] not in arm_joints and j.attrib["type"] != "fixed":
            j.attrib["type"] = "fixed"
            for tag in ("mimic", "limit", "axis", "safety_controller", "dynamics", "calibration"):
                for el in j.findall(tag):
                    j.remove(el)
    arm_only = Path(tmp.name, "pr2_right_arm.urdf")
    tree.write(arm_only)
    with quiet_stdout():  # pybullet prints a warning per link without inertia
        robot = p.loadURDF(str(whole), useFixedBase=True, physicsClientId=client)
        kit = p.loadURDF(str(kitchen), useFixedBase=True, physicsClientId=client)
        arm = p.loadURDF(str(arm_only), basePosition=[0, 0, -50], useFixedBase=True, physicsClientId=client)
    links, movable, names = _bullet_links(p, robot, client)
    arm_links, arm_movable, arm_names = _bullet_links(p, arm, client)
    assert arm_names == arm_joints, arm_names
    st = p.getLinkState(arm, arm_links[ROOT_LINK], computeForwardKinematics=1, physicsClientId=client)
    return Bullet(p, client, robot, kit, links, movable, names, arm, arm_movable, arm_links[TOOL_LINK], pose_of(p, st[4], st[5]), tmp, urdf_joints(urdf))


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """File descriptor 1 to /dev/null (C code's prints included)."""
    sys.stdout.flush()
    saved = os.dup(1)
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    try:
        yield
    finally:
        os.dup2(saved, 1)
        os.close(null)
        os.close(saved)


def pose_of(p: Any, pos: Any, orn: Any) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
    t[:3, 3] = pos
    return t


def quaternion_xyzw(r: np.ndarray) -> list[float]:
    """A rotation matrix as (x, y, z, w), pybullet's order."""
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2.0
    x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2.0, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2.0, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2.0, r[1, 0] - r[0, 1])
    return [x, y, z, w]


def bullet_whole_values(b: Bullet, values: dict[str, float]) -> list[list[float]]:
    """Every movable joint of the whole robot, mimics included, in pybullet's order."""
    allv = all_joint_values(values, b.joints)
    return [[allv.get(n, 0.0)] for n in b.movable_names]


def bullet_collides(b: Bullet, base: tuple[float, float, float], whole: list[list[float]]) -> bool:
    """Robot against the kitchen: pose the robot, run the collision pipeline, any contact at distance <= 0."""
    p, c = b.p, b.client
    x, y, yaw = base
    p.resetBasePositionAndOrientation(b.robot, [x, y, 0.0], [0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)], physicsClientId=c)
    p.resetJointStatesMultiDof(b.robot, b.movable, whole, physicsClientId=c)
    p.performCollisionDetection(physicsClientId=c)
    return any(cp[8] <= 0.0 for cp in p.getContactPoints(b.robot, b.kitchen, physicsClientId=c))


# pybullet's damping of its DLS IK. Tried on 30 targets: 0.1 reached the
# tolerances on 14, 1e-2 on 26, 1e-3 on 29, 1e-5 on 30 (and fastest); its
# null-space variant (lowerLimits/upperLimits/jointRanges/restPoses) on 0.
BULLET_IK_DAMPING = 1e-5


def bullet_ik(b: Bullet, target_world: np.ndarray, q0: np.ndarray, restarts: np.ndarray, prm: IkParams, check: Any) -> np.ndarray | None:
    """pybullet's calculateInverseKinematics (damped least squares) from the
    start pose, then from each restart configuration, `prm.iterations`
    internal iterations per attempt; `check` (Pinocchio's FK and the limits,
    the same test as every solver's) accepts a solution, else the next
    attempt starts."""
    p, c = b.p, b.client
    pos = target_world[:3, 3].tolist()
    orn = quaternion_xyzw(target_world[:3, :3])
    damping = [BULLET_IK_DAMPING] * len(b.arm_indices)
    for attempt in range(prm.attempts):
        start = q0 if attempt == 0 else restarts[attempt - 1]
        p.resetJointStatesMultiDof(b.arm, b.arm_indices, [[v] for v in start], physicsClientId=c)
        q = np.array(
            p.calculateInverseKinematics(
                b.arm, b.arm_tool, pos, orn, jointDamping=damping,
                maxNumIterations=prm.iterations, residualThreshold=prm.position_tolerance * 1e-3, physicsClientId=c,
            )
        )
        if check(q):
            return q
    return None


# ---------------------------------------------------------------- python-fcl


@dataclass
class Fcl:
    """python-fcl (FCL 0.7): the same convex hulls (coal's qhull hull points,
    triangulated by scipy) and boxes in two dynamic AABB-tree managers; link
    poses from Pinocchio's FK (one C++ call), pushed to FCL per geometry."""

    fcl: Any
    objects: list[Any]
    robot_manager: Any
    kitchen_manager: Any


def setup_fcl(p: Pin, boxes: list[Box]) -> Fcl:
    import fcl
    from scipy.spatial import ConvexHull

    n_robot = robot_geometry_count(p, boxes)
    objects = []
    import coal

    for g in list(p.geom_model.geometryObjects)[:n_robot]:
        s = g.geometry
        if isinstance(s, coal.Box):
            shape = fcl.Box(*(2.0 * np.asarray(s.halfSide)))
        elif isinstance(s, coal.Cylinder):
            shape = fcl.Cylinder(s.radius, 2.0 * s.halfLength)
        elif isinstance(s, coal.Sphere):
            shape = fcl.Sphere(s.radius)
        else:
            pts = np.asarray(s.points(), dtype=np.float64)
            tri = ConvexHull(pts).simplices
            faces = np.hstack([np.full((len(tri), 1), 3), tri]).ravel()
            shape = fcl.Convex(pts, len(tri), faces)
        objects.append(fcl.CollisionObject(shape, fcl.Transform()))
    kitchen = [fcl.CollisionObject(fcl.Box(*b.size), fcl.Transform(b.pose[:3, :3], b.pose[:3, 3])) for b in boxes]
    rm, km = fcl.DynamicAABBTreeCollisionManager(), fcl.DynamicAABBTreeCollisionManager()
    rm.registerObjects(objects)
    km.registerObjects(kitchen)
    rm.setup()
    km.setup()
    return Fcl(fcl, objects, rm, km)


def fcl_collides(f: Fcl, p: Pin, q: np.ndarray) -> bool:
    pin, fcl = p.pin, f.fcl
    pin.framesForwardKinematics(p.planar_model, p.planar_data, q)
    pin.updateGeometryPlacements(p.planar_model, p.planar_data, p.geom_model, p.geom_data)
    omg = p.geom_data.oMg
    for i, o in enumerate(f.objects):
        m = omg[i]
        o.setTransform(fcl.Transform(m.rotation, m.translation))
    f.robot_manager.update()
    data = fcl.CollisionData()
    f.robot_manager.collide(f.kitchen_manager, data, fcl.defaultCollisionCallback)
    return bool(data.result.is_collision)

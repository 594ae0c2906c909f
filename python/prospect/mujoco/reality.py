"""`MujocoReality`: a process-module backend (see `prospect.run`) whose
motions are carried out by MuJoCo's physics on a converted scene.

* `navigate` drives the base's planar joints along the straight line to the
  goal (plus the scene's base noise), at the scene's drive and turn speeds,
  under position control; a base that ends more than `BASE_TOLERANCE_M`
  off is `navigation-goal-not-reached`.
* `move_arm` solves IK (prospect's solver, from the joints MuJoCo reports)
  and runs minimum-jerk joint trajectories, each segment timed so that no
  joint exceeds `VELOCITY_SHARE` of its URDF velocity limit: to the first
  key pose along the first candidate path that keeps `PATH_MARGIN_M` from
  the environment and the objects (`_path_clear`: the joint-space line, the
  Cartesian line, via `ABOVE_M` above it; else the joint-space line), then
  along the Cartesian straight line between key poses. A contact of the
  robot with the environment pressing harder than `HIT_FORCE_N`, or of the
  arm with an object harder than `TOUCH_FORCE_N` (`TARGET_PUSH_N` on the
  object it reaches for), stops the motion
  (`manipulation-goal-in-collision`). `park_arms` picks its path the same
  way among lift-then-park, straight, and staged paths.
* `grip` closes the gripper with the asked force (the finger actuator's
  force limit): fingers that close on nothing are
  `gripper-closed-completely`. The grasp assist: when both fingers press on
  the object, a weld between palm and object is switched on; it stays on
  while the force it carries is below what the grip's friction could hold
  (`2 * mu * force`). Above that the object slips: the weld goes off, the
  object falls, and the motion fails with `gripper-closed-completely`
  ("dropped while carried"). `release` switches it off and opens.
* `detect` returns MuJoCo's true poses of the objects in the camera's field
  of view, with the scene's perception noise.
* `delivered(transports)` judges a run: an object is delivered when, after
  settling, it rests upright within `DELIVERY_RADIUS_M` of its target.
"""

from __future__ import annotations

import copy
import math
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Set, Tuple

import numpy as np

from prospect.mujoco.convert import ENV_BIT, OBJECT_BIT, ROBOT_BIT, ConvertedScene, quat_matrix

#: How far (metres) the base may end from its goal before navigation fails.
BASE_TOLERANCE_M = 0.08
#: The share of each joint's velocity limit a trajectory may use at its peak.
VELOCITY_SHARE = 0.8
#: Contact force (N) of the robot on the environment that counts as a hit.
HIT_FORCE_N = 40.0
#: Delivered: within this distance (metres) of the target, upright.
DELIVERY_RADIUS_M = 0.10
#: Upright: the object's z axis within this angle (radians) of the vertical.
UPRIGHT_RAD = math.radians(20.0)
#: Friction coefficient of the fingers on an object (for the grasp assist).
GRIP_MU = 1.0
#: Finger lever (m): finger force = actuator torque / lever.
FINGER_LEVER_M = 0.1
#: How far (radians, metres) a joint may end from its goal.
GOAL_TOLERANCE_RAD = 0.03
#: Penetration (metres) of the robot into the environment after a drive that
#: counts as having driven into it.
PENETRATION_M = 0.01
#: How far (metres) park_arms first lifts each tool straight up.
PARK_LIFT_M = 0.08
#: Physics steps between two controller updates (4 ms each).
SUBSTEPS = 3
#: The physics step (seconds) while the base drives: the robot and what it
#: holds pass through the environment then, so nothing but resting objects
#: and the base's own joints are simulated, and a coarser step keeps them
#: stable (MuJoCo's contact time constant is 20 ms).
DRIVE_TIMESTEP = 0.008
#: Clearance (metres) a planned arm path keeps between the robot (and what it
#: holds) and the environment and the objects: closer, a sampled
#: configuration counts as blocked. It covers the controllers' tracking error.
PATH_MARGIN_M = 0.02
#: Samples per segment (at least) when a joint-space path is checked for
#: clearance, and the largest joint step (radians) between two samples.
PATH_SAMPLES = 4
PATH_STEP_RAD = 0.02
#: Height (metres) above the first key pose of an approach from which the
#: tool comes down when the direct path is blocked.
ABOVE_M = 0.12
#: Length (metres) of the Cartesian steps between two key poses.
CARTESIAN_STEP_M = 0.02
#: Contact force (N) of an arm's link on an object it does not hold that
#: stops an arm motion (the approach would push or tip the object).
TOUCH_FORCE_N = 1.0
#: The same for the object the arm reaches for (a slight push of it is no
#: harm: the fingers close around it).
TARGET_PUSH_N = 5.0


def _plan_failure(cls: str, message: str) -> Exception:
    from prospect import PlanFailure

    return PlanFailure(cls, message)


def _min_jerk(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10 - 15 * s + 6 * s * s)


def _yaw_of(m: np.ndarray) -> float:
    return math.atan2(m[1, 0], m[0, 0])


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class MujocoReality:
    """The physics reality of one scenario run: pass it as `backend` to
    `prospect.run`. `scene` is the prospect `Scene`, `converted` its
    conversion (`prospect.mujoco.convert`), `seed` seeds the noise."""

    def __init__(self, scene: Any, converted: ConvertedScene, seed: int = 1) -> None:
        import mujoco

        self._mj = mujoco
        self.scene = scene
        self.c = converted
        self.m = converted.model
        self.d = mujoco.MjData(self.m)
        #: A copy of the model whose robot and object geoms have a margin of
        #: `PATH_MARGIN_M`, and its data, for checking planned paths.
        self.plan_model = copy.deepcopy(self.m)
        movable = np.array([int(self.m.body_rootid[self.m.geom_bodyid[g]]) != 0 for g in range(self.m.ngeom)])
        self.plan_model.geom_margin[movable] = PATH_MARGIN_M
        self.scratch = mujoco.MjData(self.plan_model)
        noise = converted.scene.get("noise", {}) or {}
        self.noise = noise
        self.timing = converted.scene.get("timing", {}) or {}
        self.rng = np.random.default_rng([int(noise.get("seed", 0)) & 0xFFFFFFFF, int(seed) & 0xFFFFFFFFFFFFFFFF])
        self.robot = scene.robot
        #: Held object per arm (while the weld is on), and the grip force.
        self.held: Dict[str, Tuple[str, float]] = {}
        #: An (arm, object) whose object slipped out during the current motion.
        self._dropped: Optional[Tuple[str, str]] = None
        #: Arms that reached for an object and have not released it since.
        self.engaged: Set[str] = set()
        #: Physics failures raised, by class name.
        self.raised: Dict[str, int] = {}
        self._arm_links_cache: Dict[str, Set[int]] = {}
        self._ids()
        self._reset()

    # ------------------------------------------------------------ set-up

    def _id(self, kind: Any, name: str) -> int:
        i = self._mj.mj_name2id(self.m, kind, name)
        if i < 0:
            raise KeyError(name)
        return int(i)

    def _ids(self) -> None:
        mj, m = self._mj, self.m
        B, J, A, E = mj.mjtObj.mjOBJ_BODY, mj.mjtObj.mjOBJ_JOINT, mj.mjtObj.mjOBJ_ACTUATOR, mj.mjtObj.mjOBJ_EQUALITY
        self.jq = {}
        self.jv = {}
        for j in range(m.njnt):
            n = mj.mj_id2name(m, J, j)
            if n:
                self.jq[n] = int(m.jnt_qposadr[j])
                self.jv[n] = int(m.jnt_dofadr[j])
        self.act = {}
        for a in range(m.nu):
            n = mj.mj_id2name(m, A, a)
            if n and n.startswith("act:"):
                self.act[n[4:]] = a
        self.robot_bodies = {self._id(B, b) for b in self.c.robot.bodies}
        self.object_body = {o: self._id(B, o) for o in self.c.objects}
        self.body_object = {v: k for k, v in self.object_body.items()}
        self.weld = {}
        for e in range(m.neq):
            n = mj.mj_id2name(m, E, e)
            if n and n.startswith("grasp:"):
                _, arm, obj = n.split(":", 2)
                self.weld[(arm, obj)] = e
        self.fingers: Dict[str, Tuple[Set[int], Set[int]]] = {}
        self.arm_bodies: Dict[str, Set[int]] = {}
        self.palm: Dict[str, int] = {}
        for arm, arm_info in self.c.robot.arms.items():
            fl = [f for f in arm_info["fingers"] if "_l_" in f or "left" in f]
            fr = [f for f in arm_info["fingers"] if f not in fl]
            self.fingers[arm] = ({self._id(B, f) for f in fl}, {self._id(B, f) for f in fr})
            if arm_info["palm"]:
                self.palm[arm] = self._id(B, arm_info["palm"])
        self.root_of = {arm: self._id(B, info["root"]) for arm, info in self.c.robot.arms.items()}
        cam = self.c.robot.camera.get("frame")
        self.camera = self._id(B, cam) if cam else None
        self.has_base = "base_x" in self.jq
        self.env_geoms = np.array([g for g in range(m.ngeom) if int(m.geom_bodyid[g]) == 0], dtype=int)

    def _reset(self) -> None:
        mj, m, d = self._mj, self.m, self.d
        mj.mj_resetData(m, d)
        world = self.scene.world()
        x, y, yaw = world.base
        if self.has_base:
            for n, v in (("base_x", x), ("base_y", y), ("base_yaw", yaw)):
                d.qpos[self.jq[n]] = v
                d.ctrl[self.act[n]] = v
        for n, v in world.joints.items():
            if n in self.jq:
                d.qpos[self.jq[n]] = v
            if n in self.act:
                d.ctrl[self.act[n]] = v
        # Mimic joints follow their leaders from the start.
        for e in range(m.neq):
            if m.eq_type[e] == mj.mjtEq.mjEQ_JOINT:
                j1, j2 = m.eq_obj1id[e], m.eq_obj2id[e]
                c = m.eq_data[e]
                d.qpos[m.jnt_qposadr[j1]] = c[0] + c[1] * d.qpos[m.jnt_qposadr[j2]]
        mj.mj_forward(m, d)
        self._settle(0.5)

    # ------------------------------------------------------------ stepping

    def _advance(self, seconds: float, on_step: Any = None) -> None:
        n = max(1, int(round(seconds / (self.m.opt.timestep * SUBSTEPS))))
        for i in range(n):
            if on_step is not None:
                on_step(i / n)
            self._mj.mj_step(self.m, self.d, nstep=SUBSTEPS)
            self._check_held()

    def _settle(self, seconds: float) -> None:
        self._advance(seconds)

    def _contacts(self) -> Iterable[Tuple[int, int, float]]:
        """(body1, body2, normal force) of every active contact."""
        mj, m, d = self._mj, self.m, self.d
        f = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            mj.mj_contactForce(m, d, i, f)
            yield int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2]), abs(float(f[0]))

    def _weld_force(self, e: int) -> float:
        d = self.d
        rows = np.nonzero((d.efc_type == self._mj.mjtConstraint.mjCNSTR_EQUALITY) & (d.efc_id == e))[0]
        if len(rows) == 0:
            return 0.0
        return float(np.linalg.norm(d.efc_force[rows[:3]]))

    def _check_held(self) -> None:
        for arm, (obj, force) in list(self.held.items()):
            e = self.weld[(arm, obj)]
            if self._weld_force(e) > 2 * GRIP_MU * force:
                self.d.eq_active[e] = 0
                del self.held[arm]
                self._dropped = (arm, obj)

    def _moving(self, joints: Iterable[str]) -> Set[int]:
        """The bodies that the joints `joints` move (their subtrees)."""
        mj, m = self._mj, self.m
        tops = {int(m.jnt_bodyid[self._id(mj.mjtObj.mjOBJ_JOINT, j)]) for j in joints}
        out = set()
        for b in range(m.nbody):
            a = b
            while a > 0:
                if a in tops:
                    out.add(b)
                    break
                a = int(m.body_parentid[a])
        return out

    def _penetrating(self) -> Optional[Tuple[str, float, str]]:
        """The deepest penetration of a robot body (or a held object) into the
        environment deeper than `PENETRATION_M`: (body, depth, environment geom)."""
        mj, m, d = self._mj, self.m, self.d
        bodies = set(self.robot_bodies) | {self.object_body[o] for o, _ in self.held.values()}
        worst: Optional[Tuple[str, float, str]] = None
        for i, b, g in self._environment_contacts(bodies):
            depth = -float(d.contact[i].dist)
            if depth > PENETRATION_M and (worst is None or depth > worst[1]):
                worst = (mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, b), depth, mj.mj_id2name(m, mj.mjtObj.mjOBJ_GEOM, g))
        return worst

    def _environment_contacts(self, bodies: Set[int]) -> List[Tuple[int, int, int]]:
        """The contacts between a body of `bodies` and the static environment
        (the world body): (contact index, that body, the environment geom)."""
        m, d = self.m, self.d
        out = []
        for i in range(d.ncon):
            c = d.contact[i]
            b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
            if b1 == 0 and b2 in bodies:
                out.append((i, b2, int(c.geom1)))
            elif b2 == 0 and b1 in bodies:
                out.append((i, b1, int(c.geom2)))
        return out

    def _hits(self, moving: Set[int]) -> List[str]:
        """Bodies of `moving` that press on the environment harder than
        `HIT_FORCE_N`, with what they hit."""
        mj, m, d = self._mj, self.m, self.d
        out = []
        f = np.zeros(6)
        for i, b, g in self._environment_contacts(moving):
            mj.mj_contactForce(m, d, i, f)
            if abs(float(f[0])) >= HIT_FORCE_N:
                env = self.c.env_geoms.get(mj.mj_id2name(m, mj.mjtObj.mjOBJ_GEOM, g) or "", "the environment")
                out.append(f"{mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, b)} hit {env}")
        return out

    def _run_trajectory(
        self,
        waypoints: Sequence[Dict[str, float]],
        durations: Sequence[float],
        check_hits: bool,
        what: str,
        guard: Optional[str] = None,
        target: Optional[str] = None,
    ) -> float:
        """Drives the actuators through `waypoints` (joint -> target), each
        segment in its duration; returns the seconds taken. With `guard` (an
        arm), a link of that arm pressing on an object it does not hold
        harder than `TOUCH_FORCE_N` (`TARGET_PUSH_N` on `target`) stops the
        motion too: the arm goes back to the waypoint before and the motion
        fails."""
        self._dropped = None
        if len(waypoints) == 1 and all(
            abs(self._q(j) - v) < GOAL_TOLERANCE_RAD / 4 and abs(float(self.d.ctrl[self.act[j]]) - v) < 1e-9
            for j, v in waypoints[0].items()
        ):
            # Already there and commanded there: nothing moves.
            return 0.0
        moving = self._moving(waypoints[0]) if check_hits else set()
        # Contacts pressing already when the motion begins do not stop it
        # (it may be what frees the arm).
        pressing = set(self._hits(moving)) if moving else set()
        start = {j: float(self.d.ctrl[self.act[j]]) for j in waypoints[0]}
        t0 = float(self.d.time)
        prev = start
        touched_before = set(self._touches(guard, target)) if guard else set()
        for wp, dur in zip(waypoints, durations):
            def set_ctrl(s: float, a: Mapping[str, float] = prev, b: Mapping[str, float] = wp) -> None:
                k = _min_jerk(s)
                for j, v in b.items():
                    self.d.ctrl[self.act[j]] = a.get(j, v) + (v - a.get(j, v)) * k

            n = max(1, int(round(dur / (self.m.opt.timestep * SUBSTEPS))))
            for i in range(n):
                set_ctrl((i + 1) / n)
                self._mj.mj_step(self.m, self.d, nstep=SUBSTEPS)
                self._check_held()
                if self._dropped is not None:
                    self._hold()
                    self._raise_drop(what)
                if moving and i % 4 == 0:
                    hits = [h for h in self._hits(moving) if h not in pressing]
                    if hits:
                        # The controller stops and backs off to where the motion began.
                        for j, v in start.items():
                            self.d.ctrl[self.act[j]] = v
                        self._advance(0.5)
                        self._count("manipulation-goal-in-collision")
                        raise _plan_failure(
                            "manipulation-goal-in-collision", f"{what}: {hits[0]} on the way"
                        )
                if guard:
                    touched = [t for t in self._touches(guard, target) if t not in touched_before]
                    if touched:
                        # Felt by the fingers' and the arm's force sensing:
                        # stop, and back off along the path.
                        for j, v in prev.items():
                            self.d.ctrl[self.act[j]] = v
                        self._advance(0.5)
                        self._count("manipulation-goal-in-collision")
                        raise _plan_failure("manipulation-goal-in-collision", f"{what}: {touched[0]} on the way")
            prev = wp
        # Settle until the joints are within GOAL_TOLERANCE_RAD (at most 1 s).
        last = waypoints[-1]
        for _ in range(10):
            if max(abs(self._q(j) - v) for j, v in last.items()) < GOAL_TOLERANCE_RAD / 4:
                break
            self._advance(0.1)
        if self._dropped is not None:
            self._raise_drop(what)
        return float(self.d.time) - t0

    def _touches(self, arm: str, target: Optional[str] = None) -> List[str]:
        """The objects (not held) that a link of `arm` presses on harder
        than `TOUCH_FORCE_N` (`TARGET_PUSH_N` on `target`), as "link
        touched object"."""
        mj, m = self._mj, self.m
        mine = self._arm_links(arm)
        held = {self.object_body[o] for o, _ in self.held.values()}
        out = []
        tb = self.object_body.get(target, -1) if target else -1
        for b1, b2, f in self._contacts():
            if f < TOUCH_FORCE_N:
                continue
            for b, o in ((b1, b2), (b2, b1)):
                if o == tb and f < TARGET_PUSH_N:
                    continue
                if b in mine and o in self.body_object and o not in held:
                    out.append(f"{mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, b)} touched the {self.body_object[o]}")
        return out

    def _arm_links(self, arm: str) -> Set[int]:
        if arm not in self._arm_links_cache:
            self._arm_links_cache[arm] = self._moving(self.c.robot.arms[arm]["joints"][:1])
        return self._arm_links_cache[arm]

    def _pressing(self, arm: str) -> str:
        """What the arm's links press on (for a failure's message)."""
        mj, m = self._mj, self.m
        mine = self._arm_links(arm)
        seen = []
        for b1, b2, f in self._contacts():
            if f < 1.0:
                continue
            for b, o in ((b1, b2), (b2, b1)):
                if b in mine and o not in mine:
                    seen.append(f"{mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, b)} on {mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, o)} ({f:.0f} N)")
        return ": " + ", ".join(sorted(set(seen))[:3]) if seen else ""

    def _raise_drop(self, what: str) -> None:
        assert self._dropped is not None
        arm, obj = self._dropped
        self._dropped = None
        self._count("gripper-closed-completely")
        raise _plan_failure("gripper-closed-completely", f"{what}: the {obj} slipped out of the {arm} gripper while carried")

    def _hold(self) -> None:
        """Holds every actuator where its joint is now."""
        for j, a in self.act.items():
            self.d.ctrl[a] = self.d.qpos[self.jq[j]]

    def _count(self, cls: str) -> None:
        self.raised[cls] = self.raised.get(cls, 0) + 1

    def _q(self, j: str) -> float:
        return float(self.d.qpos[self.jq[j]])

    def _duration(self, frm: Mapping[str, float], to: Mapping[str, float], minimum: float = 0.4) -> float:
        t = minimum
        for j, v in to.items():
            vel = self.c.robot.actuated.get(j, ("", 0, 0, 1.0))[3] * VELOCITY_SHARE
            t = max(t, 1.875 * abs(v - frm.get(j, v)) / max(vel, 1e-6))
        return t


    # ------------------------------------------------------------ path checks

    def _blocked(self, config: Mapping[str, float], target: Optional[str] = None) -> Set[Tuple[int, int]]:
        """Whether the robot at joint values `config` (the others as now),
        with what it holds carried along, would be inside the static
        environment or inside an object it does not hold (MuJoCo's own
        geometry, kinematics only: a planner's check against its collision
        map): the (body, obstacle geom) pairs closer than `PATH_MARGIN_M`.
        The object `target` (the one the arm reaches for) is no obstacle."""
        mj, m, sd = self._mj, self.plan_model, self.scratch
        sd.qpos[:] = self.d.qpos
        for j, v in config.items():
            sd.qpos[self.jq[j]] = v
        mj.mj_kinematics(m, sd)
        held: List[int] = []
        for arm, (obj, _f) in self.held.items():
            p, o = self.palm[arm], self.object_body[obj]
            rp = self.d.xmat[p].reshape(3, 3)
            rel_p = rp.T @ (self.d.xpos[o] - self.d.xpos[p])
            rel_r = rp.T @ self.d.xmat[o].reshape(3, 3)
            sp = sd.xmat[p].reshape(3, 3)
            adr = int(m.jnt_qposadr[m.body_jntadr[o]])
            sd.qpos[adr : adr + 3] = sd.xpos[p] + sp @ rel_p
            q = np.zeros(4)
            mj.mju_mat2Quat(q, (sp @ rel_r).reshape(-1))
            sd.qpos[adr + 3 : adr + 7] = q
            held.append(o)
        if held:
            mj.mj_kinematics(m, sd)
        mj.mj_collision(m, sd)
        bodies = self.robot_bodies | set(held)
        ignore = self.object_body.get(target, -1) if target else -1
        out: Set[Tuple[int, int]] = set()
        for i in range(sd.ncon):
            c = sd.contact[i]
            b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
            if float(c.dist) >= PATH_MARGIN_M or ignore in (b1, b2):
                continue
            # The environment and the objects not held (a planner's depth-
            # sensed collision map has them) are obstacles.
            o1 = b1 == 0 or (b1 in self.body_object and b1 not in held)
            o2 = b2 == 0 or (b2 in self.body_object and b2 not in held)
            if o1 and b2 in bodies:
                out.add((b2, int(c.geom1)))
            elif o2 and b1 in bodies:
                out.add((b1, int(c.geom2)))
        return out

    def _path_clear(self, start: Mapping[str, float], waypoints: Sequence[Mapping[str, float]], target: Optional[str] = None) -> bool:
        """Whether the joint-space path from `start` through `waypoints`
        stays out of the obstacles (`_blocked`), sampled at most
        `PATH_STEP_RAD` apart in every joint (contacts already there at
        `start` excepted)."""
        already = self._blocked(start, target)
        prev = dict(start)
        for wp in waypoints:
            span = max((abs(v - prev.get(j, v)) for j, v in wp.items()), default=0.0)
            n = max(PATH_SAMPLES, int(math.ceil(span / PATH_STEP_RAD)))
            for k in range(1, n + 1):
                s = k / n
                if self._blocked({j: prev.get(j, v) + (v - prev.get(j, v)) * s for j, v in wp.items()}, target) - already:
                    return False
            prev = dict(wp)
        return True

    def _solve(self, arm: str, target_world: np.ndarray, q: np.ndarray) -> Optional[Dict[str, float]]:
        """IK of the arm's tool at `target_world` seeded with `q`: joint ->
        value (unbounded joints unwrapped next to `q`), or None."""
        a = self.c.robot.arms[arm]
        root = self.root_of[arm]
        t_root = np.eye(4)
        t_root[:3, :3] = self.d.xmat[root].reshape(3, 3)
        t_root[:3, 3] = self.d.xpos[root]
        try:
            sol = self.robot.ik(self.robot.arms[arm], np.linalg.inv(t_root) @ target_world, q0=q)
        except Exception:
            return None
        out = {}
        for j, v, prev in zip(a["joints"], np.asarray(sol.q, dtype=float), q):
            lo, hi = self.c.robot.actuated[j][1:3]
            if math.isinf(lo) and math.isinf(hi):
                v = prev + _wrap(v - prev)
            out[j] = float(v)
        return out

    # ------------------------------------------------------------ the process modules

    def localize(self) -> Tuple[float, float, float]:
        """Where the base truly is."""
        if not self.has_base:
            return self.scene.world().base
        return (self._q("base_x"), self._q("base_y"), _wrap(self._q("base_yaw")))

    def joint_states(self) -> Dict[str, float]:
        """The actuated joints as MuJoCo has them, but for the grippers (the
        belief keeps its own opening, since it holds an object where it
        believed it: a finger closed on the true object would pierce the
        believed one)."""
        keep = {a["gripper_joint"] for a in self.c.robot.arms.values()}
        # Nor an arm that reached for an object until it released it: set
        # from outside, the belief's grasp no longer matches its hand.
        for arm in set(self.held) | self.engaged:
            keep |= set(self.c.robot.arms[arm]["joints"])
        return {j: self._q(j) for j in self.c.robot.actuated if j not in keep}

    def navigate(self, x: float, y: float, yaw: float) -> float:
        if not self.has_base:
            return 0.0
        b = self.noise.get("base", {}) or {}
        gx = x + self.rng.normal(0, float(b.get("position_sigma_m", 0.0)))
        gy = y + self.rng.normal(0, float(b.get("position_sigma_m", 0.0)))
        gyaw = yaw + self.rng.normal(0, float(b.get("yaw_sigma_rad", 0.0)))
        fx, fy, fyaw = self._q("base_x"), self._q("base_y"), self._q("base_yaw")
        gyaw = fyaw + _wrap(gyaw - fyaw)
        dist = math.hypot(gx - fx, gy - fy)
        v = float(self.timing.get("drive_speed_mps", 0.3))
        w = float(self.timing.get("turn_speed_radps", 0.5))
        dur = max(0.5, 1.875 * max(dist / v, abs(gyaw - fyaw) / w))
        # No path planner: while driving, the robot and what it holds pass
        # through the environment (the belief has checked the goal).
        saved = self.m.geom_conaffinity.copy()
        ghost = self._ghost_geoms()
        self.m.geom_conaffinity[ghost] &= ~ENV_BIT
        self.m.geom_conaffinity[self.env_geoms] &= ~(ROBOT_BIT | OBJECT_BIT)
        self.m.geom_conaffinity[self.free_object_geoms()] |= ENV_BIT
        step = float(self.m.opt.timestep)
        self.m.opt.timestep = DRIVE_TIMESTEP
        try:
            took = self._run_trajectory([{"base_x": gx, "base_y": gy, "base_yaw": gyaw}], [dur], False, "navigate")
            self.m.opt.timestep = step
            self.m.geom_conaffinity[:] = saved
            self._mj.mj_forward(self.m, self.d)
            inside = self._penetrating()
            if inside:
                # It would not have driven into the furniture: back to where it came from.
                self.m.geom_conaffinity[ghost] &= ~ENV_BIT
                self.m.geom_conaffinity[self.env_geoms] &= ~(ROBOT_BIT | OBJECT_BIT)
                self.m.opt.timestep = DRIVE_TIMESTEP
                self._run_trajectory([{"base_x": fx, "base_y": fy, "base_yaw": fyaw}], [dur], False, "navigate")
                self.m.opt.timestep = step
                self.m.geom_conaffinity[:] = saved
                self._count("navigation-goal-in-collision")
                raise _plan_failure(
                    "navigation-goal-in-collision", f"at the goal {inside[0]} is {inside[1] * 100:.1f} cm inside {inside[2]}"
                )
        finally:
            self.m.opt.timestep = step
            self.m.geom_conaffinity[:] = saved
        err = math.hypot(self._q("base_x") - gx, self._q("base_y") - gy)
        if err > BASE_TOLERANCE_M:
            self._count("navigation-goal-not-reached")
            raise _plan_failure("navigation-goal-not-reached", f"the base stopped {err:.2f} m from its goal")
        return took

    def _ghost_geoms(self) -> np.ndarray:
        """The geoms of the robot and of the objects it holds."""
        bodies = set(self.robot_bodies) | {self.object_body[o] for o, _ in self.held.values()}
        return np.array([g for g in range(self.m.ngeom) if int(self.m.geom_bodyid[g]) in bodies], dtype=int)

    def free_object_geoms(self) -> np.ndarray:
        """The geoms of the objects not held (they keep resting on the environment)."""
        held = {self.object_body[o] for o, _ in self.held.values()}
        bodies = set(self.object_body.values()) - held
        return np.array([g for g in range(self.m.ngeom) if int(self.m.geom_bodyid[g]) in bodies], dtype=int)

    def _lift(self, arm: str, up: float) -> Dict[str, float]:
        """The arm's joints with its tool `up` metres higher, if IK finds them."""
        a = self.c.robot.arms[arm]
        mj = self._mj
        tool = self._id(mj.mjtObj.mjOBJ_BODY, a["tool"])
        root = self.root_of[arm]
        t_root = np.eye(4)
        t_root[:3, :3] = self.d.xmat[root].reshape(3, 3)
        t_root[:3, 3] = self.d.xpos[root]
        target = np.eye(4)
        target[:3, :3] = self.d.xmat[tool].reshape(3, 3)
        target[:3, 3] = self.d.xpos[tool] + [0.0, 0.0, up]
        q = np.array([self._q(j) for j in a["joints"]])
        try:
            sol = self.robot.ik(self.robot.arms[arm], np.linalg.inv(t_root) @ target, q0=q)
        except Exception:
            return {}
        return {j: self._q(j) + _wrap(float(v) - self._q(j)) for j, v in zip(a["joints"], sol.q)}

    def park_arms(self) -> float:
        """Moves each arm to its park pose along the first of these
        joint-space paths that is clear of the environment: lift the tool by
        `PARK_LIFT_M` (when IK allows) then straight to park; straight to
        park; lift, fold every joint but the first (the shoulder pan) to
        park, then the pan; lift, the pan first, then the rest. When none is
        clear the first is run, and physics judges it."""
        took = 0.0
        for arm in self.c.robot.arms:
            joints = self.c.robot.arms[arm]["joints"]
            park = {j: self._near(j, v) for j, v in zip(joints, self.c.robot.arms[arm]["park"])}
            if all(abs(self._q(j) - v) < 0.05 for j, v in park.items()):
                continue
            cur = {j: self._q(j) for j in joints}
            lift = self._lift(arm, PARK_LIFT_M)
            pan = joints[0]
            candidates: List[List[Dict[str, float]]] = []
            if lift:
                candidates.append([lift, park])
            candidates.append([park])
            base = lift or cur
            candidates.append(([lift] if lift else []) + [{**park, pan: base[pan]}, park])
            candidates.append(([lift] if lift else []) + [{**base, pan: park[pan]}, park])
            path = next((c for c in candidates if self._path_clear(cur, c)), candidates[0])
            durations = []
            prev: Mapping[str, float] = cur
            for wp in path:
                durations.append(self._duration(prev, wp))
                prev = wp
            took += self._run_trajectory(path, durations, True, f"park_arms ({arm})", guard=arm)
        return took

    def _near(self, j: str, v: float) -> float:
        """`v`, for a joint without limits the equivalent angle nearest now."""
        lo, hi = self.c.robot.actuated[j][1:3]
        if math.isinf(lo) and math.isinf(hi):
            return self._q(j) + _wrap(v - self._q(j))
        return v

    def move_torso(self, height: float) -> float:
        t = self.c.robot.torso
        if t is None:
            return 0.0
        wp = {t: float(height)}
        return self._run_trajectory([wp], [self._duration({t: self._q(t)}, wp)], True, "move_torso")

    def look_at(self, point: Sequence[float]) -> float:
        cam = self.c.robot.camera
        pan, tilt = cam.get("pan_joint"), cam.get("tilt_joint")
        if not pan or not tilt:
            return 0.0
        mj = self._mj
        B = mj.mjtObj.mjOBJ_BODY
        p = np.asarray(point, dtype=float)
        pan_body = self.m.jnt_bodyid[self._id(mj.mjtObj.mjOBJ_JOINT, pan)]
        tilt_body = self.m.jnt_bodyid[self._id(mj.mjtObj.mjOBJ_JOINT, tilt)]
        parent = self.m.body_parentid[pan_body]
        r = self.d.xmat[parent].reshape(3, 3)
        v = r.T @ (p - self.d.xpos[pan_body])
        pan_v = math.atan2(v[1], v[0])
        w = r.T @ (p - self.d.xpos[tilt_body])
        tilt_v = math.atan2(-w[2], math.hypot(w[0], w[1]))
        del B
        wp = {}
        for j, val in ((pan, pan_v), (tilt, tilt_v)):
            lo, hi = self.c.robot.actuated[j][1:3]
            wp[j] = min(max(val, lo), hi)
        cur = {j: self._q(j) for j in wp}
        return self._run_trajectory([wp], [self._duration(cur, wp)], False, "look_at")

    def detect(self, object_type: str) -> List[Tuple[str, np.ndarray]]:
        p = self.noise.get("perception", {}) or {}
        cam = self.c.robot.camera
        held = {o for o, _ in self.held.values()}
        out: List[Tuple[str, np.ndarray]] = []
        if self.camera is None:
            return out
        c = self.d.xpos[self.camera]
        r = self.d.xmat[self.camera].reshape(3, 3)
        hfov = math.radians(float(cam.get("horizontal_fov_deg", 60.0))) / 2
        vfov = math.radians(float(cam.get("vertical_fov_deg", 45.0))) / 2
        lo, hi = (float(v) for v in cam.get("range", [0.0, 10.0]))
        for name, ty in self.c.objects.items():
            if ty != object_type or name in held:
                continue
            b = self.object_body[name]
            pos = self.d.xpos[b].copy()
            v = r.T @ (pos - c)
            dist = float(np.linalg.norm(v))
            if v[2] <= 0 or not (lo <= dist <= hi):
                continue
            if abs(math.atan2(v[0], v[2])) > hfov or abs(math.atan2(v[1], v[2])) > vfov:
                continue
            if self.rng.random() < float(p.get("miss_probability", 0.0)):
                continue
            ref = float(p.get("reference_distance_m", 2.0)) or 2.0
            sigma = max(float(p.get("min_position_sigma_m", 0.0)), float(p.get("position_sigma_m", 0.0)) * dist / ref)
            dx, dy = self.rng.normal(0, sigma), self.rng.normal(0, sigma)
            dyaw = self.rng.normal(0, float(p.get("yaw_sigma_rad", 0.0)))
            if self.rng.random() < float(p.get("axis_flip_probability", 0.0)):
                dyaw += math.pi
            rot = self.d.xmat[b].reshape(3, 3)
            cz, sz = math.cos(dyaw), math.sin(dyaw)
            rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
            pose = np.eye(4)
            pose[:3, :3] = rz @ rot
            pose[:3, 3] = [pos[0] + dx, pos[1] + dy, pos[2]]
            out.append((name, pose))
        return out

    def _tool_pose(self, arm: str) -> np.ndarray:
        """The (4, 4) world pose of the arm's tool frame, as MuJoCo has it."""
        b = self._id(self._mj.mjtObj.mjOBJ_BODY, self.c.robot.arms[arm]["tool"])
        t = np.eye(4)
        t[:3, :3] = self.d.xmat[b].reshape(3, 3)
        t[:3, 3] = self.d.xpos[b]
        return t

    def _cartesian(self, arm: str, p0: np.ndarray, p1: np.ndarray, seed: np.ndarray) -> Optional[List[Dict[str, float]]]:
        """Joint waypoints that take the tool from pose `p0` to pose `p1`
        along the straight line, in steps of `CARTESIAN_STEP_M` (orientation
        interpolated), IK at each seeded with the one before; None when a
        step has no solution or jumps (a joint moving more than 0.5 rad)."""
        mj = self._mj
        joints = self.c.robot.arms[arm]["joints"]
        q0, q1 = np.zeros(4), np.zeros(4)
        mj.mju_mat2Quat(q0, np.ascontiguousarray(p0[:3, :3]).reshape(-1))
        mj.mju_mat2Quat(q1, np.ascontiguousarray(p1[:3, :3]).reshape(-1))
        if float(q0 @ q1) < 0:
            q1 = -q1
        angle = 2 * math.acos(min(1.0, abs(float(q0 @ q1))))
        n = max(1, int(math.ceil(max(float(np.linalg.norm(p1[:3, 3] - p0[:3, 3])) / CARTESIAN_STEP_M, angle / 0.1))))
        out: List[Dict[str, float]] = []
        for i in range(1, n + 1):
            s = i / n
            t = np.eye(4)
            t[:3, 3] = p0[:3, 3] + (p1[:3, 3] - p0[:3, 3]) * s
            q = q0 + (q1 - q0) * s
            q /= np.linalg.norm(q)
            r = np.zeros(9)
            mj.mju_quat2Mat(r, q)
            t[:3, :3] = r.reshape(3, 3)
            sol = self._solve(arm, t if i < n else p1, seed)
            if sol is None or max(abs(sol[j] - v) for j, v in zip(joints, seed)) > 0.5:
                return None
            out.append(sol)
            seed = np.array([sol[j] for j in joints])
        return out

    def move_arm(self, arm: str, key_poses: np.ndarray, touching: Optional[str]) -> float:
        """The arm's tool through `key_poses`. To the first along the first
        path clear of the environment of: the joint-space line; the
        Cartesian straight line; the joint-space line to `ABOVE_M` above it,
        then straight down (else the joint-space line, and physics judges
        it). Between the others along the Cartesian straight line in steps
        of `CARTESIAN_STEP_M` (IK at each)."""
        if touching is not None:
            self.engaged.add(arm)
        a = self.c.robot.arms[arm]
        joints = a["joints"]
        q = np.array([self._q(j) for j in joints])
        cur = dict(zip(joints, q))
        poses = [np.asarray(t, dtype=float) for t in np.asarray(key_poses, dtype=float)]
        first = self._solve(arm, poses[0], q)
        if first is None:
            self._count("manipulation-pose-unreachable")
            raise _plan_failure("manipulation-pose-unreachable", "no IK solution for key pose 0 from where the arm is")
        waypoints: List[Dict[str, float]] = [first]
        if not self._path_clear(cur, [first], touching):
            candidates: List[List[Dict[str, float]]] = []
            line = self._cartesian(arm, self._tool_pose(arm), poses[0], q)
            if line:
                candidates.append(line)
            above = poses[0].copy()
            above[2, 3] += ABOVE_M
            via = self._solve(arm, above, q)
            if via is not None:
                down = self._cartesian(arm, above, poses[0], np.array([via[j] for j in joints]))
                if down:
                    candidates.append([via] + down)
            waypoints = next((c for c in candidates if self._path_clear(cur, c, touching)), waypoints)
        for k in range(1, len(poses)):
            prev_q = np.array([waypoints[-1][j] for j in joints])
            line = self._cartesian(arm, poses[k - 1], poses[k], prev_q)
            if line is None:
                goal = self._solve(arm, poses[k], prev_q)
                if goal is None:
                    self._count("manipulation-pose-unreachable")
                    raise _plan_failure("manipulation-pose-unreachable", f"no IK solution for key pose {k} from where the arm is")
                line = [goal]
            waypoints.extend(line)
        durations = []
        prev: Mapping[str, float] = cur
        for wp in waypoints:
            durations.append(self._duration(prev, wp, minimum=0.15))
            prev = wp
        took = self._run_trajectory(waypoints, durations, True, f"move_arm {arm}", guard=arm, target=touching)
        err, worst = max((abs(self._q(j) - v), j) for j, v in waypoints[-1].items())
        if err > GOAL_TOLERANCE_RAD:
            self._count("manipulation-goal-not-reached")
            raise _plan_failure(
                "manipulation-goal-not-reached", f"the {arm} arm stopped {err:.2f} rad from its last key pose ({worst}){self._pressing(arm)}"
            )
        return took

    def _gripper_joint_of(self, arm: str, opening: float) -> float:
        a = self.c.robot.arms[arm]
        (o0, o1), (j0, j1) = a["opening"], a["joint_range"]
        s = 0.0 if o1 == o0 else (opening - o0) / (o1 - o0)
        return j0 + min(max(s, 0.0), 1.0) * (j1 - j0)

    def _opening(self, arm: str) -> float:
        a = self.c.robot.arms[arm]
        (o0, o1), (j0, j1) = a["opening"], a["joint_range"]
        s = 0.0 if j1 == j0 else (self._q(a["gripper_joint"]) - j0) / (j1 - j0)
        return o0 + s * (o1 - o0)

    def _set_finger_force(self, arm: str, newtons: float) -> None:
        j = self.c.robot.arms[arm]["gripper_joint"]
        tau = newtons * FINGER_LEVER_M
        self.m.actuator_forcerange[self.act[j]] = [-tau, tau]

    def set_gripper(self, arm: str, opening: float) -> float:
        j = self.c.robot.arms[arm]["gripper_joint"]
        if j is None:
            return 0.0
        self._set_finger_force(arm, 50.0)
        wp = {j: self._gripper_joint_of(arm, opening)}
        return self._run_trajectory([wp], [0.5], False, f"set_gripper {arm}")

    def _touching(self, arm: str, obj: str) -> Tuple[float, float]:
        """The contact force of each finger (left, right) on `obj`."""
        left, right = self.fingers[arm]
        ob = self.object_body[obj]
        fl = fr = 0.0
        for b1, b2, f in self._contacts():
            other = b2 if b1 == ob else (b1 if b2 == ob else None)
            if other is None:
                continue
            if other in left:
                fl += f
            elif other in right:
                fr += f
        return fl, fr

    def grip(self, arm: str, object: str, force: float) -> float:
        a = self.c.robot.arms[arm]
        j = a["gripper_joint"]
        if j is None or object not in self.object_body:
            raise _plan_failure("gripper-low-level-failure", f"cannot grip {object!r} with the {arm} arm")
        force = float(force) if force and force > 0 else 30.0
        self._set_finger_force(arm, force)
        t0 = float(self.d.time)
        self.d.ctrl[self.act[j]] = a["joint_range"][0]
        self._dropped = None
        self._advance(0.6)
        if self._opening(arm) < 0.004:
            self._count("gripper-closed-completely")
            raise _plan_failure("gripper-closed-completely", f"the {arm} gripper closed on nothing")
        fl, fr = self._touching(arm, object)
        if fl < 1.0 or fr < 1.0:
            self._count("gripper-closed-completely")
            raise _plan_failure(
                "gripper-closed-completely",
                f"the {arm} gripper closed to {self._opening(arm) * 100:.1f} cm without both fingers on the {object}",
            )
        self._weld_on(arm, object)
        # The weld takes over the squeeze: the fingers hold where they
        # closed, so that the weld carries only the object's load.
        self.d.ctrl[self.act[j]] = self._q(j)
        self._advance(0.1)
        self.held[arm] = (object, force)
        return float(self.d.time) - t0

    def _weld_on(self, arm: str, obj: str) -> None:
        """Switches the grasp weld on at the current relative pose."""
        mj = self._mj
        e = self.weld[(arm, obj)]
        p, o = self.palm[arm], self.object_body[obj]
        rp = self.d.xmat[p].reshape(3, 3)
        rel_pos = rp.T @ (self.d.xpos[o] - self.d.xpos[p])
        rel = np.zeros(4)
        q_p, q_o = self.d.xquat[p], self.d.xquat[o]
        q_pinv = np.zeros(4)
        mj.mju_negQuat(q_pinv, q_p)
        mj.mju_mulQuat(rel, q_pinv, q_o)
        data = self.m.eq_data[e]
        data[0:3] = 0.0  # anchor on body2's origin
        data[3:6] = rel_pos
        data[6:10] = rel
        data[10] = 1.0
        self.d.eq_active[e] = 1

    def release(self, arm: str) -> float:
        t0 = float(self.d.time)
        self.engaged.discard(arm)
        if arm in self.held:
            obj, _ = self.held.pop(arm)
            self.d.eq_active[self.weld[(arm, obj)]] = 0
        a = self.c.robot.arms[arm]
        j = a["gripper_joint"]
        if j is not None:
            self._set_finger_force(arm, 50.0)
            self.d.ctrl[self.act[j]] = a["joint_range"][1]
        self._advance(0.6)
        return float(self.d.time) - t0

    # ------------------------------------------------------------ judging

    def object_pose(self, name: str) -> np.ndarray:
        """The true (4, 4) pose of object `name`."""
        b = self.object_body[name]
        t = np.eye(4)
        t[:3, :3] = self.d.xmat[b].reshape(3, 3)
        t[:3, 3] = self.d.xpos[b]
        return t

    def delivered(self, transports: Sequence[Mapping[str, Any]], settle_s: float = 1.0) -> Dict[str, bool]:
        """After `settle_s` of settling, which transports' objects rest
        upright within `DELIVERY_RADIUS_M` of their targets (and are not
        held)."""
        self._advance(settle_s)
        held = {o for o, _ in self.held.values()}
        out = {}
        for t in transports:
            name = t["object"]
            pose = self.object_pose(name)
            target = np.asarray(t["target"], dtype=float)
            near = float(np.linalg.norm(pose[:3, 3] - target[:3, 3])) <= DELIVERY_RADIUS_M
            upright = float(pose[2, 2]) >= math.cos(UPRIGHT_RAD)
            out[name] = bool(near and upright and name not in held)
        return out


__all__ = ["MujocoReality", "quat_matrix"]

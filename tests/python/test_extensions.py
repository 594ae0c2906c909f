"""Extension points in Python, inside with_projected_task_tree: a cost
function as a callable and a process-module backend as an object; an
exception in either becomes a failed rollout or a plan failure with its
cause, or (KeyboardInterrupt) a clear Python error, never a crash."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np
import pytest

import prospect


@pytest.fixture(scope="module")
def scene() -> prospect.Scene:
    return prospect.Scene.breakfast()


def test_a_python_cost_function_ranks_the_rollouts(scene: prospect.Scene) -> None:
    seen: list[tuple[int, tuple[float, float, float]]] = []

    def prefer_left(rollout: prospect.Rollout, base: tuple[float, float, float]) -> float:
        assert rollout.success and rollout.parameters is not None and rollout.tree is not None
        seen.append((rollout.index, base))
        return (0.0 if rollout.parameters.arm == "left" else 10.0) + rollout.index * 0.01

    record = prospect.project(scene, "milk", seed=1, projection=prospect.ProjectionSettings(rollouts=8, max_rollouts=8, cost=prefer_left))
    assert record.cost_function == "prefer_left"
    ranked = [r for r in record.rollouts if r.cost is not None]
    assert sorted(i for i, _ in seen) == [r.index for r in ranked] and ranked
    assert record.chosen == min(ranked, key=lambda r: r.cost or 0.0).index
    start = scene.world().base
    assert all(b == pytest.approx(start) for _, b in seen)
    if any(r.parameters and r.parameters.arm == "left" for r in ranked):
        assert record.chosen_parameters is not None and record.chosen_parameters.arm == "left"


def test_an_exception_in_the_cost_function_fails_its_rollout(scene: prospect.Scene) -> None:
    def fragile(rollout: prospect.Rollout, base: Any) -> float:
        if rollout.index == 0:
            raise ValueError("no cost for rollout zero")
        return float(rollout.index)

    record = prospect.project(scene, "milk", seed=1, projection=prospect.ProjectionSettings(rollouts=8, max_rollouts=8, cost=fragile))
    zero = record.rollouts[0]
    if zero.tree is not None and zero.tree.successful_fetch_and_deliver_params():
        assert not zero.success and zero.cost is None
        assert zero.outcome is not None and "ValueError: no cost for rollout zero" in zero.outcome
    others = [r for r in record.rollouts[1:] if r.cost is not None]
    assert others and record.chosen == min(r.index for r in others)
    # A cost function that is not callable, or returns no number, is refused or fails the rollout.
    with pytest.raises(TypeError):
        prospect.ProjectionSettings(cost=3)  # type: ignore[arg-type]
    bad = prospect.project(scene, "milk", seed=1, projection=prospect.ProjectionSettings(cost=lambda r, b: "cheap"))  # type: ignore[arg-type,return-value]
    assert bad.chosen is None and all(r.outcome and "ValueError" in r.outcome for r in bad.rollouts if r.tree and r.tree.successful_fetch_and_deliver_params())


def test_a_python_cost_function_in_runs_and_experiments(scene: prospect.Scene) -> None:
    calls = []

    def distance_like(rollout: prospect.Rollout, base: Any) -> float:
        calls.append(rollout.index)
        return rollout.sim_time_s

    run = prospect.run(scene, seed=2, projection=prospect.ProjectionSettings(cost=distance_like))
    assert calls and all(r.cost_function == "distance_like" for r in run.projections)
    report = prospect.experiment(scene, runs=2, run_threads=2, projection=prospect.ProjectionSettings(cost=distance_like))
    assert report.cost == "distance_like"


class Recorder:
    """A process-module backend that records what a robot would be asked to
    do, and can be told to fail."""

    def __init__(self, fail_arm: Optional[str] = None, error: Optional[BaseException] = None) -> None:
        self.calls: list[tuple[Any, ...]] = []
        self.fail_arm = fail_arm
        self.error = error

    def navigate(self, x: float, y: float, yaw: float) -> float:
        self.calls.append(("navigate", x, y, yaw))
        return 3.0

    def move_torso(self, height: float) -> None:
        self.calls.append(("move_torso", height))

    def look_at(self, point: tuple[float, float, float]) -> None:
        self.calls.append(("look_at", point))

    def move_arm(self, arm: str, key_poses: np.ndarray, touching: Optional[str]) -> float:
        assert key_poses.ndim == 3 and key_poses.shape[1:] == (4, 4)
        self.calls.append(("move_arm", arm, len(key_poses), touching))
        if arm == self.fail_arm:
            if self.error is not None:
                raise self.error
            raise prospect.PlanFailure("manipulation-goal-not-reached", f"the {arm} arm's controller is off")
        return 1.0

    def set_gripper(self, arm: str, opening: float) -> None:
        self.calls.append(("set_gripper", arm, opening))

    def grip(self, arm: str, obj: str, force: float) -> None:
        self.calls.append(("grip", arm, obj))

    def release(self, arm: str) -> None:
        self.calls.append(("release", arm))


def test_a_python_backend_runs_the_plans_with_projection(scene: prospect.Scene) -> None:
    robot = Recorder()
    run = prospect.run(scene, seed=1, projection=prospect.ProjectionSettings(), backend=robot)
    names = [c[0] for c in robot.calls]
    for method in ("navigate", "move_torso", "look_at", "move_arm", "set_gripper", "grip", "release"):
        assert method in names, method
    grips = [c for c in robot.calls if c[0] == "grip"]
    assert [g[2] for g in grips if any(t.object == g[2] and t.success for t in run.transports)]
    assert sum(t.success for t in run.transports) >= 3
    # The durations the robot reported are the simulated times of its motions.
    going = [t for t in run.tree.nodes if t.name == "going" and t.outcome == "succeeded"]
    assert going and all(t.ended_at is not None and t.started_at is not None and t.ended_at - t.started_at == pytest.approx(3.0) for t in going)
    assert run.projections and all(len(p.rollouts) >= 1 for p in run.projections)


def test_a_plan_failure_from_python_keeps_its_class(scene: prospect.Scene) -> None:
    robot = Recorder(fail_arm="right")
    run = prospect.run(scene, seed=1, projection=prospect.ProjectionSettings(), backend=robot)
    assert any(c[0] == "move_arm" and c[1] == "right" for c in robot.calls)
    failures = [t.failure for t in run.tree.nodes if t.failure is not None and "controller is off" in t.failure.message]
    assert failures and {f.failure_class for f in failures} == {"manipulation-goal-not-reached"}
    # The plans went on with the other arm: nothing succeeded with the right one.
    assert all(t.arm != "right" for t in run.transports if t.success)
    assert any(t.success for t in run.transports)


def test_an_exception_in_a_python_backend_is_a_low_level_failure(scene: prospect.Scene) -> None:
    robot = Recorder(fail_arm="right", error=RuntimeError("driver timeout"))
    run = prospect.run(scene, seed=1, projection=prospect.ProjectionSettings(), backend=robot)
    raised = [t.failure for t in run.tree.nodes if t.failure is not None and t.failure.origin == t.path and "driver timeout" in t.failure.message]
    assert raised
    for f in raised:
        assert f.failure_class == "manipulation-low-level-failure"
        assert "move_arm raised RuntimeError: driver timeout" in f.message


def test_keyboard_interrupt_in_a_backend_stops_the_run(scene: prospect.Scene) -> None:
    class Interrupted(Recorder):
        def navigate(self, x: float, y: float, yaw: float) -> float:
            super().navigate(x, y, yaw)
            if sum(c[0] == "navigate" for c in self.calls) == 3:
                raise KeyboardInterrupt
            return 1.0

    robot = Interrupted()
    with pytest.raises(KeyboardInterrupt):
        prospect.run(scene, seed=1, projection=prospect.ProjectionSettings(), backend=robot)
    assert sum(c[0] == "navigate" for c in robot.calls) == 3  # nothing moved after it
    assert robot.calls[-1][0] == "navigate"


def test_a_backend_that_returns_nonsense_fails_the_motion(scene: prospect.Scene) -> None:
    class Nonsense:
        def navigate(self, x: float, y: float, yaw: float) -> str:
            return "soon"

        def detect(self, object_type: str) -> list[tuple[str, Any]]:
            return [("teapot", np.eye(4))]

    run = prospect.run(scene, seed=1, backend=Nonsense())
    assert not any(t.success for t in run.transports)
    messages = [t.failure.message for t in run.tree.nodes if t.failure is not None]
    assert any("expected seconds" in m for m in messages)


def test_a_backend_with_perception_and_localisation(scene: prospect.Scene) -> None:
    where = {o["name"]: o["pose"] for o in scene.objects}

    class Perceiving(Recorder):
        def __init__(self) -> None:
            super().__init__()
            self.base = scene.world().base

        def navigate(self, x: float, y: float, yaw: float) -> float:
            self.base = (x + 0.01, y, yaw)  # the real robot stops a centimetre off
            return super().navigate(x, y, yaw)

        def localize(self) -> tuple[float, float, float]:
            return self.base

        def detect(self, object_type: str) -> list[tuple[str, Any]]:
            return [(n, p) for n, p in where.items() if n == object_type]

    robot = Perceiving()
    run = prospect.run(scene, seed=1, projection=prospect.ProjectionSettings(), backend=robot)
    assert sum(t.success for t in run.transports) >= 3


class KinematicRobot:
    """A backend that goes where it is told, kinematically, and reports its
    joints: IK (prospect's solver, seeded with its own joints) of each arm
    motion's last key pose, the park pose on `park_arms`, the torso."""

    def __init__(self, scene: prospect.Scene, report: bool) -> None:
        self.robot = scene.robot
        world = scene.world()
        self.base = tuple(world.base)
        self.q = dict(world.joints)
        self.report = report
        self.torso = [j for j in self.q if "torso" in j]

    def navigate(self, x: float, y: float, yaw: float) -> None:
        self.base = (x, y, yaw)

    def localize(self) -> tuple[float, ...]:
        return self.base

    def move_torso(self, height: float) -> None:
        for j in self.torso:
            self.q[j] = height

    def park_arms(self) -> None:
        for chain in self.robot.arms.values():
            if chain.park is not None:
                self.q.update(zip(chain.joint_names, (float(v) for v in chain.park)))

    def move_arm(self, arm: str, key_poses: Any, touching: Optional[str]) -> None:
        chain = self.robot.arms[arm]
        x, y, yaw = self.base
        base = np.eye(4)
        base[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
        base[:2, 3] = [x, y]
        root = base @ self.robot.fk(self.q)[chain.root]
        q0 = [self.q[j] for j in chain.joint_names]
        sol = self.robot.ik(chain, np.linalg.inv(root) @ np.asarray(key_poses[-1]), q0=q0)
        self.q.update(zip(chain.joint_names, (float(v) for v in sol.q)))

    def joint_states(self) -> dict[str, float]:
        if not self.report:
            return {}
        names = set(self.torso)
        for chain in self.robot.arms.values():
            names |= set(chain.joint_names)
        return {j: self.q[j] for j in names}


def test_joint_states_of_an_arm_that_holds_an_object_keep_it_in_the_hand(scene: prospect.Scene) -> None:
    # The robot reports every arm joint, also while an arm holds an object
    # (its own IK solutions, not the belief's): the belief's held object
    # follows the hand it is set to, and the run delivers as it does when
    # the robot reports nothing.
    quiet = prospect.run(scene, seed=1, backend=KinematicRobot(scene, report=False))
    told = prospect.run(scene, seed=1, backend=KinematicRobot(scene, report=True))
    delivered = [t.object for t in quiet.transports if t.success]
    assert len(delivered) >= 3
    assert [t.object for t in told.transports if t.success] == delivered
    assert [(t.arm, t.grasp) for t in told.transports] == [(t.arm, t.grasp) for t in quiet.transports]

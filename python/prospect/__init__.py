"""prospect: fast plan projection for mobile manipulators.

The kinematics and collision queries of the Rust crates, with numpy::

    import prospect
    robot = prospect.Robot.load("assets/robots/pr2/pr2.toml")
    poses = robot.fk({"torso_lift_joint": 0.2})          # link name -> (4, 4)
    target = robot.chain("right").fk(robot.chain("right").park)
    solution = robot.ik("right", target)                   # IkSolution, or IkNotConverged
    world = prospect.World(robot, "assets/kitchen/kitchen.urdf")
    world.set_base(0.0, 0.0, 0.0)
    print(world.collisions())                              # [((kind, name), (kind, name)), ...]

Scenes, designators, plans and task trees (each function's docstring has
an example that runs as a test)::

    scene = prospect.Scene.breakfast()                     # or prospect.Scene.load(path)
    pick = prospect.Designator.parse("(an action (type picking-up) (arm left))")
    run = prospect.run(scene, seed=1, project=True)        # results.ScenarioRun
    ok, as_json = run.transports[0].success, run.to_dict() # the CLI's `run --json`
    answers = run.tree.query("action_subtask(P, fetching, T, A), task_outcome(T, succeeded)")
    record = prospect.project(scene, "milk", cost=lambda rollout, base: rollout.failures)
    report = prospect.experiment(scene, runs=2)            # Ctrl-C stops it cleanly

A process-module backend written in Python drives the plans' motions (see
`run`): `prospect.run(scene, project=True, backend=MyRobot())`. Sweeps of
many experiment configurations run on Ray or a local process pool, with
one Parquet row per run: `prospect.sweep(prospect.grid(rollouts=[1, 4]),
"sweep.parquet")` (see `prospect.sweeps`).
"""

from __future__ import annotations

from typing import Any, Callable, Optional, Tuple, Union

from prospect import _native
from prospect._native import (
    Chain,
    DescriptionError,
    Designator,
    Failure,
    IkError,
    IkNotConverged,
    IkSolution,
    KinematicsError,
    LoadError,
    ParseError,
    PlanFailure,
    PlanningError,
    ProspectError,
    Robot,
    Scene,
    SceneError,
    Task,
    TaskTree,
    UrdfError,
    World,
    __version__,
)
from prospect.results import (
    Estimate,
    ExperimentReport,
    Parameters,
    ProjectionRecord,
    ProjectionSummary,
    Rollout,
    ScenarioRun,
    Summary,
    TransportResult,
)
from prospect.sweeps import grid, sweep

__all__ = [
    "Chain",
    "DescriptionError",
    "Designator",
    "Estimate",
    "ExperimentReport",
    "Failure",
    "IkError",
    "IkNotConverged",
    "IkSolution",
    "KinematicsError",
    "LoadError",
    "Parameters",
    "ParseError",
    "PlanFailure",
    "PlanningError",
    "ProjectionRecord",
    "ProjectionSummary",
    "ProspectError",
    "Robot",
    "Rollout",
    "Scene",
    "ScenarioRun",
    "SceneError",
    "Summary",
    "Task",
    "TaskTree",
    "TransportResult",
    "UrdfError",
    "World",
    "__version__",
    "experiment",
    "grid",
    "project",
    "run",
    "sweep",
]

#: A cost function: `cost(rollout, base) -> float`, lower is better; `base`
#: is the robot's current base pose `(x, y, yaw)`.
CostFunction = Callable[[Rollout, Tuple[float, float, float]], float]
Cost = Union[str, CostFunction]


def _native_cost(cost: Cost) -> Any:
    """The native form of a cost argument: a name, or a callable that
    receives the rollout as the native layer hands it (dict and tree)."""
    if isinstance(cost, str):
        return cost
    if not callable(cost):
        raise TypeError('cost must be "distance", "failures" or a callable (rollout, base) -> float')

    def native(d: Any, tree: Optional[TaskTree], base: Tuple[float, float, float]) -> float:
        return float(cost(Rollout.from_native(d, tree), base))

    return native


def _cost_name(cost: Cost) -> Optional[str]:
    return None if isinstance(cost, str) else getattr(cost, "__name__", "python")


def _scene(scene: Optional[Scene]) -> Scene:
    return Scene.breakfast() if scene is None else scene


def run(
    scene: Optional[Scene] = None,
    *,
    seed: int = 1,
    project: bool = False,
    rollouts: int = 4,
    max_rollouts: Optional[int] = None,
    cost: Cost = "distance",
    reproject: Union[None, float, Tuple[float, float]] = None,
    backend: Any = None,
    pose_margin: float = 0.05,
    deadline_ms: Optional[float] = None,
    projection_threads: Optional[int] = None,
) -> ScenarioRun:
    """One scenario run: every transport of `scene` (default: the breakfast
    scene), in order, in the simulated reality seeded with `seed`; with
    `project=True` each fetch and deliver is first projected
    (`with_projected_task_tree`: `rollouts` per batch, up to `max_rollouts`,
    ranked by `cost`). `reproject` (metres, or (metres, radians)) projects
    again when re-perception moved the object by more than that.
    `pose_margin`, `deadline_ms` and `projection_threads` are as for
    `project`.

    `backend` replaces the simulated reality with process modules written in
    Python: an object with any of the methods `navigate(x, y, yaw)`,
    `park_arms()`, `move_torso(height)`, `look_at((x, y, z))`,
    `detect(object_type) -> [(name, (4, 4) pose), ...]`,
    `move_arm(arm, key_poses (K, 4, 4), touching)`,
    `set_gripper(arm, opening)`, `grip(arm, object, force)`, `release(arm)`
    (each returns the seconds it took, or None), and optionally
    `localize() -> (x, y, yaw)` and `joint_states() -> {joint: value}` to
    report where the robot truly is. Every motion is checked in the robot's
    belief first (reachability, collisions); a missing method is carried out
    in the belief only. A method that raises fails that motion: raise
    `prospect.PlanFailure(failure_class, message)` for a failure class of the
    paper; any other exception becomes the motion's low-level failure with
    the exception in its message, and the plans' failure handling goes on.
    A run with a backend is judged by the belief.

    >>> class MyRobot:
    ...     def __init__(self): self.log = []
    ...     def navigate(self, x, y, yaw):
    ...         self.log.append(("navigate", round(x, 2), round(y, 2)))  # send the goal here
    ...         return 2.0                                               # seconds it took
    ...     def move_arm(self, arm, key_poses, touching):
    ...         if arm == "left":
    ...             raise prospect.PlanFailure("manipulation-goal-not-reached", "left arm controller is off")
    >>> robot = MyRobot()
    >>> r = prospect.run(seed=1, project=True, backend=robot)
    >>> len(r.transports), robot.log[0][0]
    (5, 'navigate')
    """
    native = _native.run(
        _scene(scene),
        seed=seed,
        project=project,
        rollouts=rollouts,
        max_rollouts=max_rollouts,
        cost=_native_cost(cost),
        cost_name=_cost_name(cost),
        reproject=reproject,
        backend=backend,
        pose_margin=pose_margin,
        deadline_ms=deadline_ms,
        projection_threads=projection_threads,
    )
    return ScenarioRun.from_native(native)


def project(
    scene: Optional[Scene] = None,
    object: str = "milk",
    *,
    seed: int = 1,
    rollouts: int = 4,
    max_rollouts: Optional[int] = None,
    cost: Cost = "distance",
    pose_margin: float = 0.05,
    deadline_ms: Optional[float] = None,
    projection_threads: Optional[int] = None,
) -> ProjectionRecord:
    """One projection of fetching and delivering `object` of `scene`
    (default: the breakfast scene) to its target, from the scene's initial
    belief: `rollouts` rollouts per batch (further batches while none
    succeeded, up to `max_rollouts`), ranked by `cost`: "distance" (the
    paper's), "failures", or a Python callable `cost(rollout, base)` where
    `rollout` is a `prospect.Rollout` (with its task tree) and `base` the
    robot's `(x, y, yaw)`. An exception in the callable fails that rollout,
    with the exception in its `outcome`; the others are still ranked.

    A key pose counts as reachable only if it stays reachable with the
    target moved `pose_margin` metres in each horizontal direction (0: the
    paper's projection). `deadline_ms` bounds the projection's wall time:
    rollouts still running then stop at their next motion and the best one
    that succeeded in time is chosen (the default, None, keeps the result a
    function of the seed alone). `projection_threads` runs the rollouts on
    a pool of that many threads (default: rayon's, one per core; 1 runs
    them one after the other and leaves the other cores to the rest of the
    robot); without a deadline no result depends on it.

    >>> def fewest_failures_then_right_arm(rollout, base):
    ...     p = rollout.parameters
    ...     return rollout.failures + (0.0 if p.arm == "right" else 0.5)
    >>> record = prospect.project(object="milk", cost=fewest_failures_then_right_arm)
    >>> record.cost_function, record.chosen is not None
    ('fewest_failures_then_right_arm', True)
    """
    native = _native.project(
        _scene(scene),
        object,
        seed=seed,
        rollouts=rollouts,
        max_rollouts=max_rollouts,
        cost=_native_cost(cost),
        cost_name=_cost_name(cost),
        pose_margin=pose_margin,
        deadline_ms=deadline_ms,
        projection_threads=projection_threads,
    )
    return ProjectionRecord.from_native(native)


def experiment(
    scene: Optional[Scene] = None,
    runs: int = 100,
    *,
    seed: int = 1,
    rollouts: int = 4,
    max_rollouts: Optional[int] = None,
    cost: Cost = "distance",
    reproject: Union[None, float, Tuple[float, float]] = None,
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> ExperimentReport:
    """The paper's breakfast experiment on `scene` (default: the breakfast
    scene): `runs` scenario runs without projection and `runs` with it, on
    the same seeds, on `threads` threads (default: every core), with the GIL
    released; with `reproject` (metres, or (metres, radians)) a third way
    runs projection with the re-projection policy (`with_reprojection`), as
    `prospect experiment --with-reprojection`. `progress(done, total)` is
    called in this thread as runs finish. Ctrl-C stops it cleanly: no new run starts, the running ones
    finish, and `KeyboardInterrupt` is raised.

    >>> report = prospect.experiment(runs=2, threads=2)
    >>> sorted(report.to_dict()) == ["cost", "rollouts", "runs", "seed", "wall_s", "with_projection", "without_projection"]
    True
    """
    native = _native.experiment(
        _scene(scene),
        runs,
        seed=seed,
        rollouts=rollouts,
        max_rollouts=max_rollouts,
        cost=_native_cost(cost),
        cost_name=_cost_name(cost),
        reproject=reproject,
        threads=threads,
        progress=progress,
    )
    return ExperimentReport.from_native(native)

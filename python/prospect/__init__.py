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
    settings = prospect.ProjectionSettings()               # rollouts=4, cost="distance", ...
    run = prospect.run(scene, seed=1, projection=settings) # results.ScenarioRun
    ok, as_json = run.transports[0].success, run.to_dict() # the CLI's `run --json`
    answers = run.tree.query("action_subtask(P, fetching, T, A), task_outcome(T, succeeded)")
    fewest = prospect.ProjectionSettings(cost=lambda rollout, base: rollout.failures)
    record = prospect.project(scene, "milk", projection=fewest)
    report = prospect.experiment(scene, runs=2)            # Ctrl-C stops it cleanly
    suite = prospect.suite(["assets/scenes/breakfast.toml"], runs=1)  # files or directories

`ProjectionSettings` (see `prospect.settings`) holds every projection
option, with the names and defaults of the Rust struct. A process-module
backend written in Python drives the plans' motions (see `run`):
`prospect.run(scene, projection=settings, backend=MyRobot())`. Sweeps of
many experiment configurations run on Ray or a local process pool, with
one Parquet row per run: `prospect.sweep(prospect.grid(rollouts=[1, 4]),
"sweep.parquet")` (see `prospect.sweeps`).
"""

from __future__ import annotations

import os
from typing import Any, Callable, Iterable, Optional, Union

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
    FidelitySummary,
    Parameters,
    ProjectionRecord,
    ProjectionSummary,
    Rollout,
    ScenarioRun,
    SceneRow,
    SuiteReport,
    Summary,
    TransportResult,
)
from prospect.settings import COST_NAMES, Cost, CostFunction, CostName, ProjectionSettings
from prospect.sweeps import grid, scene_files, sweep

__all__ = [
    "COST_NAMES",
    "Chain",
    "Cost",
    "CostFunction",
    "CostName",
    "DescriptionError",
    "Designator",
    "Estimate",
    "ExperimentReport",
    "Failure",
    "FidelitySummary",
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
    "ProjectionSettings",
    "ProjectionSummary",
    "ProspectError",
    "Robot",
    "Rollout",
    "Scene",
    "ScenarioRun",
    "SceneError",
    "SceneRow",
    "SuiteReport",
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
    "scene_files",
    "suite",
    "sweep",
]

def _scene(scene: Optional[Scene]) -> Scene:
    return Scene.breakfast() if scene is None else scene


def _settings(projection: Any, argument: str) -> ProjectionSettings:
    if not isinstance(projection, ProjectionSettings):
        raise TypeError(f"{argument} must be a prospect.ProjectionSettings, got {projection!r}")
    return projection._native()


def run(
    scene: Optional[Scene] = None,
    *,
    seed: int = 1,
    projection: Optional[ProjectionSettings] = None,
    backend: Any = None,
) -> ScenarioRun:
    """One scenario run: every transport of `scene` (default: the breakfast
    scene), in order, in the simulated reality seeded with `seed`; with
    `projection` (a `ProjectionSettings`) each fetch and deliver is first
    projected (`with_projected_task_tree`), and with its `reproject`
    projected again when re-perception moved the object by more than that.
    None runs the plans without projection.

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
    >>> r = prospect.run(seed=1, projection=prospect.ProjectionSettings(), backend=robot)
    >>> len(r.transports), robot.log[0][0]
    (5, 'navigate')
    """
    settings = None if projection is None else _settings(projection, "projection")
    native = _native.run(_scene(scene), seed=seed, projection=settings, backend=backend)
    return ScenarioRun.from_native(native)


def project(
    scene: Optional[Scene] = None,
    object: str = "milk",
    *,
    seed: int = 1,
    projection: ProjectionSettings = ProjectionSettings(),
) -> ProjectionRecord:
    """One projection of fetching and delivering `object` of `scene`
    (default: the breakfast scene) to its target, from the scene's initial
    belief, as `projection` says (a `ProjectionSettings`: rollouts per
    batch and in all, the cost function that ranks them, the pose margin, a
    deadline and a thread count).

    >>> def fewest_failures_then_right_arm(rollout, base):
    ...     p = rollout.parameters
    ...     return rollout.failures + (0.0 if p.arm == "right" else 0.5)
    >>> settings = prospect.ProjectionSettings(cost=fewest_failures_then_right_arm)
    >>> record = prospect.project(object="milk", projection=settings)
    >>> record.cost_function, record.chosen is not None
    ('fewest_failures_then_right_arm', True)
    """
    settings = _settings(projection, "projection")
    native = _native.project(_scene(scene), object, seed=seed, projection=settings)
    return ProjectionRecord.from_native(native)


def experiment(
    scene: Optional[Scene] = None,
    runs: int = 100,
    *,
    seed: int = 1,
    projection: ProjectionSettings = ProjectionSettings(),
    run_threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
    reality: str = "simulated",
) -> ExperimentReport:
    """The paper's breakfast experiment on `scene` (default: the breakfast
    scene): `runs` scenario runs without projection and `runs` with it (as
    `projection` says), on the same seeds, on `run_threads` threads
    (default: every core), with the GIL released. With
    `projection.reproject` set, the runs with projection keep the paper's
    policy and a third way runs them with the re-projection policy
    (`with_reprojection`) at that threshold, as `prospect experiment
    --with-reprojection --reproject METRES`. `progress(done, total)` is
    called in this thread as runs finish. Ctrl-C stops it cleanly: no new
    run starts, the running ones finish, and `KeyboardInterrupt` is raised.

    `run_threads` is the pool the scenario runs share; a projection inside
    a run uses that pool too unless `projection.threads` gives it its own.

    `reality="mujoco"` executes every run in MuJoCo's physics instead of
    the simulated reality (`prospect.mujoco`, the extra `[mujoco]`): the
    runs go one after the other in this thread, each object judged
    delivered by physics; `projection.reproject` and `run_threads` are not
    used there.

    >>> report = prospect.experiment(runs=2, run_threads=2)
    >>> sorted(report.to_dict()) == ["cost", "rollouts", "runs", "seed", "wall_s", "with_projection", "without_projection"]
    True
    """
    if reality == "mujoco":
        from prospect.mujoco.experiment import experiment as mujoco_experiment, report_object

        if not isinstance(projection, ProjectionSettings):
            raise TypeError(f"projection must be a prospect.ProjectionSettings, got {projection!r}")
        d, _rows, first = mujoco_experiment(_scene(scene), runs, seed=seed, projection=projection, progress=progress)
        return report_object(d, first)
    if reality != "simulated":
        raise ValueError(f'reality must be "simulated" or "mujoco", got {reality!r}')
    settings = _settings(projection, "projection")
    native = _native.experiment(_scene(scene), runs, seed=seed, projection=settings, run_threads=run_threads, progress=progress)
    return ExperimentReport.from_native(native)


def suite(
    paths: Iterable[Union[str, "os.PathLike[str]"]],
    *,
    runs: int = 30,
    seed: int = 1,
    projection: ProjectionSettings = ProjectionSettings(),
    run_threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> SuiteReport:
    """The experiment on every scene file under `paths` (scene files, or
    directories searched for them recursively, as `prospect suite PATH...`;
    see `prospect.scene_files`): per scene `runs` runs without projection
    and `runs` with it (as `projection` says; its `reproject` is not used,
    "with projection" is the paper's policy), all seeded with `seed`, on
    `run_threads` threads (default: every core) with the GIL released.
    Returns a row per scene and the pooled row; `to_dict()` is `prospect
    suite --json`. `progress(done, total)` is called in this thread as runs
    finish; Ctrl-C stops it cleanly. For a suite too large for one machine,
    sweep it (`prospect.grid(scene=[directory])`, then
    `SweepReport.suite()`).

    >>> report = prospect.suite(["assets/scenes/breakfast.toml"], runs=1, projection=prospect.ProjectionSettings(rollouts=1, max_rollouts=1))
    >>> [r.name for r in report.scenes], report.pooled.transports
    (['breakfast'], 5)
    """
    settings = _settings(projection, "projection")
    files = scene_files(paths)
    native = _native.suite(files, runs, seed=seed, projection=settings, run_threads=run_threads, progress=progress)
    return SuiteReport.from_dict(native)

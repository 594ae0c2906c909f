"""How `with_projected_task_tree` projects: `ProjectionSettings`, shared by
`prospect.run`, `prospect.project`, `prospect.experiment` and
`prospect.sweep`, with the names and defaults of the Rust struct
`prospect_fetch_deliver::ProjectionSettings`: for instance
`ProjectionSettings(max_rollouts=4, pose_margin_m=0.0)` is the paper's
projection (one batch of 4 rollouts, no pose margin), and
`ProjectionSettings(deadline=0.05, threads=1)` decides within 50 ms on one
thread.

The settings are checked when they are made: a value out of range is a
`ValueError` (a wrong type a `TypeError`) that names the field.
`dataclasses.replace(settings, rollouts=8)` makes a changed copy, checked
again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from numbers import Integral, Real
from typing import Any, Callable, Literal, Optional, Tuple, Union, cast, get_args

from prospect.results import Rollout

__all__ = ["COST_NAMES", "Cost", "CostFunction", "CostName", "ProjectionSettings"]

#: The built-in cost functions (`prospect_fetch_deliver::cost::CostFunction`):
#: "distance" is the paper's route length from the robot's base to the pick
#: and the place base poses; "failures" the fewest failures, ties broken by
#: distance.
CostName = Literal["distance", "failures"]
#: The names of `CostName`, in order.
COST_NAMES: Tuple[str, ...] = get_args(CostName)
#: A cost function: `cost(rollout, base) -> float`, lower is better; `base`
#: is the robot's current base pose `(x, y, yaw)`.
CostFunction = Callable[[Rollout, Tuple[float, float, float]], float]
#: A built-in cost function by its name, or a Python one.
Cost = Union[CostName, CostFunction]

#: The angle of a `reproject` given in metres only (radians), as in the CLI.
REPROJECT_ANGLE_RAD = 0.5
#: The longest `deadline` (seconds): a day, as the CLI's `--deadline-ms`.
MAX_DEADLINE_S = 86_400.0


def _count(name: str, value: Any, optional: bool = False) -> Optional[int]:
    if optional and value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, Integral):
        kind = "an int >= 1 or None" if optional else "an int >= 1"
        raise TypeError(f"ProjectionSettings.{name} must be {kind}, got {value!r}")
    if value < 1:
        raise ValueError(f"ProjectionSettings.{name} must be at least 1, got {value}")
    return int(value)


def _real(name: str, value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"ProjectionSettings.{name} must be {what}, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v >= 0.0):
        raise ValueError(f"ProjectionSettings.{name} must be {what}, got {v}")
    return v


@dataclass(frozen=True)
class ProjectionSettings:
    """How a projection runs, as `prospect_fetch_deliver::ProjectionSettings`
    (the same names and defaults; the defaults are those of `prospect run
    --projection` too).

    - `rollouts`: rollouts per batch (the paper: 4, one batch).
    - `max_rollouts`: while no rollout has succeeded, further batches run up
      to this many rollouts in all; `rollouts` or less is the paper's single
      batch (a projection never runs fewer than one batch).
    - `cost`: ranks the successful rollouts: "distance" (the paper's),
      "failures", or a Python callable `cost(rollout, base) -> float` where
      `rollout` is a `prospect.Rollout` (with its task tree) and `base` the
      robot's `(x, y, yaw)`; lower is better. An exception in the callable
      fails that rollout, with the exception in its `outcome`; the others
      are still ranked. The record names it by its `__name__`.
    - `reproject`: re-project before grasping when re-perception moved the
      object by more than `(metres, radians)`; metres alone take 0.5 rad, as
      the CLI's `--reproject`. None keeps the projected choice (the paper's
      policy).
    - `pose_margin_m`: a key pose counts as reachable only if it stays
      reachable with the target moved this many metres in each horizontal
      direction; 0 is the paper's projection.
    - `deadline`: a wall-clock budget for each projection, in seconds (at
      most a day): rollouts still running then stop at their next motion,
      and the best one that succeeded in time is chosen. None (the default)
      keeps the result a function of the seed alone.
    - `threads`: each projection runs its rollouts on a pool of this many
      threads of its own; 1 runs them one after the other and leaves the
      other cores to the rest of the robot. None: the pool the caller runs
      in (rayon's, one thread per core). Without a deadline no result
      depends on it.

    >>> prospect.ProjectionSettings()
    ProjectionSettings(rollouts=4, max_rollouts=16, cost='distance', reproject=None, pose_margin_m=0.05, deadline=None, threads=None)
    >>> prospect.ProjectionSettings(reproject=0.02).reproject
    (0.02, 0.5)
    >>> prospect.ProjectionSettings(rollouts=0)
    Traceback (most recent call last):
    ...
    ValueError: ProjectionSettings.rollouts must be at least 1, got 0
    """

    rollouts: int = 4
    max_rollouts: int = 16
    cost: Cost = "distance"
    reproject: Union[None, float, Tuple[float, float]] = None
    pose_margin_m: float = 0.05
    deadline: Optional[float] = None
    threads: Optional[int] = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "rollouts", _count("rollouts", self.rollouts))
        object.__setattr__(self, "max_rollouts", _count("max_rollouts", self.max_rollouts))
        object.__setattr__(self, "threads", _count("threads", self.threads, optional=True))
        if isinstance(self.cost, str):
            if self.cost not in COST_NAMES:
                names = ", ".join(f'"{n}"' for n in COST_NAMES)
                raise ValueError(f"ProjectionSettings.cost must be one of {names} or a callable (rollout, base) -> float, got {self.cost!r}")
        elif not callable(self.cost):
            raise TypeError(f'ProjectionSettings.cost must be "distance", "failures" or a callable (rollout, base) -> float, got {self.cost!r}')
        reproject = self.reproject
        if reproject is not None:
            what = "a finite distance >= 0 (metres) or (metres >= 0, radians >= 0)"
            if isinstance(reproject, (tuple, list)):
                if len(reproject) != 2:
                    raise TypeError(f"ProjectionSettings.reproject must be {what}, got {reproject!r}")
                reproject = (_real("reproject", reproject[0], what), _real("reproject", reproject[1], what))
            else:
                reproject = (_real("reproject", reproject, what), REPROJECT_ANGLE_RAD)
            object.__setattr__(self, "reproject", reproject)
        object.__setattr__(self, "pose_margin_m", _real("pose_margin_m", self.pose_margin_m, "a finite distance >= 0 (metres)"))
        if self.deadline is not None:
            deadline = _real("deadline", self.deadline, f"a time budget from 0 to {MAX_DEADLINE_S:g} seconds")
            if deadline > MAX_DEADLINE_S:
                raise ValueError(f"ProjectionSettings.deadline must be a time budget from 0 to {MAX_DEADLINE_S:g} seconds, got {deadline}")
            object.__setattr__(self, "deadline", deadline)

    @property
    def cost_name(self) -> str:
        """The cost function's name, as a projection record gives it."""
        if isinstance(self.cost, str):
            return self.cost
        return str(getattr(self.cost, "__name__", "python"))

    def _native(self) -> "ProjectionSettings":
        """These settings as the native module reads them (by attribute): a
        Python cost function wrapped to receive the rollout as the native
        layer hands it (a dict and a task tree), under the same name."""
        if isinstance(self.cost, str):
            return self
        user = self.cost

        def native(d: Any, tree: Any, base: Tuple[float, float, float]) -> float:
            return float(user(Rollout.from_native(d, tree), base))

        native.__name__ = self.cost_name
        # Typed as the user's cost function; only the native layer calls it.
        return replace(self, cost=cast(Any, native))

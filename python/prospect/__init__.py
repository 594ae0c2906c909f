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
"""

from prospect._native import (
    Chain,
    DescriptionError,
    IkError,
    IkNotConverged,
    IkSolution,
    KinematicsError,
    LoadError,
    ParseError,
    PlanningError,
    ProspectError,
    Robot,
    SceneError,
    UrdfError,
    World,
    __version__,
)

__all__ = [
    "Chain",
    "DescriptionError",
    "IkError",
    "IkNotConverged",
    "IkSolution",
    "KinematicsError",
    "LoadError",
    "ParseError",
    "PlanningError",
    "ProspectError",
    "Robot",
    "SceneError",
    "UrdfError",
    "World",
    "__version__",
]

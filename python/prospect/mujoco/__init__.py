"""prospect.mujoco: a physics reality for prospect's plans, in MuJoCo.

The scene is converted to one MuJoCo model (`convert`), and
`MujocoReality` carries out the plans' motions in it as a process-module
backend of `prospect.run`: prospect's projection decides in its own belief,
and MuJoCo's physics judges what the chosen parameters do. `experiment`
runs the breakfast experiment both ways (without and with projection) on
the same seeds, judged by physics. See docs/mujoco.md.

    from prospect.mujoco import convert, MujocoReality
    scene = prospect.Scene.load("assets/scenes/breakfast.toml")
    reality = MujocoReality(scene, convert(scene.file), seed=1)
    run = prospect.run(scene, seed=1, backend=reality)
    print(reality.delivered(scene.transports))     # {object: delivered?}
"""

from prospect.mujoco.convert import ConversionError, ConvertedScene, convert
from prospect.mujoco.reality import MujocoReality

__all__ = ["ConversionError", "ConvertedScene", "MujocoReality", "convert"]

"""Modified IT&E: Intelligent Trial and Error with a path-aware fitness, on a MuJoCo hexapod."""

from ite import rendering as _rendering

__version__ = "0.1.0"

# Before any module of the package imports mujoco, which reads MUJOCO_GL once.
_rendering.CHOICE = _rendering.select_backend()

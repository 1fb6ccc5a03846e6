"""snaphover: vision-only hover of a 100 g flybarless helicopter.

A nonlinear Revolutor H-610 model, an OSMesa camera over textured ground, Srinivasan's Image
Interpolation Algorithm (I2A) for optic flow and snapshot displacement, and cascaded PID
control, in a C++ core driven from Python.
"""
from __future__ import annotations

from . import _core
from ._core import __version__
from . import control
from .control import AttitudeCommand, CascadedController, ControllerConfig, ControllerTrim, Pid, PidGains  # control (issue 6)

from .results import SimResult  # closed loop (issue 7)
from .wind import Dryden, Rng, Vibration  # disturbances (issue 5)
from .render import Camera, Ground, Renderer  # renderer (issue 3)

__all__ = ["__version__"]
__all__ += ["SimResult"]  # closed loop (issue 7)
__all__ += ["control", "AttitudeCommand", "CascadedController", "ControllerConfig", "ControllerTrim", "Pid", "PidGains"]
__all__ += ["Dryden", "Rng", "Vibration"]  # disturbances (issue 5)
__all__ += ["Camera", "Ground", "Renderer"]  # renderer (issue 3)

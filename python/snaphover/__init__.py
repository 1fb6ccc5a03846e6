"""snaphover: vision-only hover of a 100 g flybarless helicopter.

A nonlinear Revolutor H-610 model, an OpenGL camera (EGL or OSMesa) over textured ground, Srinivasan's Image
Interpolation Algorithm (I2A) for optic flow and snapshot displacement, and cascaded PID
control, in a C++ core driven from Python.
"""
from __future__ import annotations

from . import _core
from ._core import __version__
from . import control
from .control import AttitudeCommand, CascadedController, ControllerConfig, ControllerTrim, Pid, PidGains  # control (issue 6)
from . import tuning  # control (issue 6)

from .results import SimResult  # closed loop (issue 7)
from . import plotting, scenarios  # closed loop (issue 7)
from .sweeps import sweep  # sweeps (issue 15; pandas, dask imported only when a sweep runs)
from .wind import Dryden, Rng, Vibration  # disturbances (issue 5)
from .render import Camera, Ground, Renderer, gl_info  # renderer (issue 3; backends issue 16)
from .vision import (I2A, FlowField, PreparedImage, Shift, Similarity, Snapshot, flow_px_to_rad_s,  # vision (issue 4)
                     height_ratio, image_to_body, loom, px_to_m, px_to_rad, rad_to_m,
                     scale_change)

from .model import (  # flight dynamics (issue 2)
    CONTINUOUS_STATE_NAMES, INPUT_NAMES, STATE_NAMES, Controls, Helicopter, HelicopterParams, HelicopterState,
    LinearModel, Linearization, StateHistory, Trim,
)

__all__ = ["__version__"]
__all__ += ["CONTINUOUS_STATE_NAMES", "INPUT_NAMES", "STATE_NAMES", "Controls", "Helicopter", "HelicopterParams",
            "HelicopterState", "LinearModel", "Linearization", "StateHistory", "Trim"]  # flight dynamics (issue 2)
__all__ += ["SimResult", "plotting", "scenarios"]  # closed loop (issue 7)
__all__ += ["sweep"]  # sweeps (issue 15)
__all__ += ["control", "tuning", "AttitudeCommand", "CascadedController", "ControllerConfig", "ControllerTrim", "Pid", "PidGains"]
__all__ += ["Dryden", "Rng", "Vibration"]  # disturbances (issue 5)
__all__ += ["Camera", "Ground", "Renderer", "gl_info"]  # renderer (issue 3; backends issue 16)
__all__ += ["I2A", "FlowField", "PreparedImage", "Shift", "Similarity", "Snapshot", "flow_px_to_rad_s",  # vision (issue 4)
            "height_ratio", "image_to_body", "loom", "px_to_m", "px_to_rad", "rad_to_m",
            "scale_change"]

"""snaphover: vision-only hover of a 100 g flybarless helicopter.

A nonlinear Revolutor H-610 model, a camera over textured ground (a CPU renderer, or OpenGL
through EGL or OSMesa), Srinivasan's Image Interpolation Algorithm (I2A) for optic flow and
snapshot displacement, and cascaded PID control, in a C++ core driven from Python. The physics
and the conventions the code implements are the docs' *The model* page (:ref:`model-frames`
onwards).

Everything a user touches is importable from here: the scenarios and their settings
(:class:`Scenario`, :mod:`snaphover.scenarios`), the closed loop (:class:`ClosedLoop`, its
:class:`ClosedLoopConfig`, each frame's :class:`FrameObservation`, the mission's :class:`Event`
and the source and action enumerations, :class:`TelemetryTooLarge` for a run refused for its
memory), results and sweeps (:class:`SimResult`,
:func:`sweep`), and the parts (model, wind, renderer, vision, control). The compiled core's
classes are documented here; ``snaphover._core`` is the compiled module behind them, its other
names are internals.

Examples
--------
>>> import snaphover as sh
>>> scenario = sh.scenarios.snapshot_2d(seed=1, duration=1.0)
>>> result = scenario.run()
>>> result.status, result.position.shape
('ok', (50, 3))
"""
from __future__ import annotations

from . import _core as _core  # the compiled core: its other names are internals

#: The package's version (the compiled core's, which the build stamps from pyproject.toml).
__version__: str = _core.__version__

# The closed loop and its configuration (C++ types, used as they are).
from ._core import (ClosedLoop, ClosedLoopConfig, Estimate, Event, EventKind, ExternalEstimate, FrameObservation,
                    GustConvection, HeightSource, HorizontalSource, LockState, ScaleMode, SnapshotLostAction,
                    SnapshotTrigger, TelemetryTooLarge, VisionLostAction, VisionMeasurement)

# Flight dynamics.
from .model import (CONTINUOUS_STATE_NAMES, INPUT_NAMES, STATE_NAMES, Controls, Helicopter, HelicopterParams,
                    HelicopterState, LinearModel, Linearization, StateHistory, Trim)

# Control and its tuning.
from . import control, tuning
from .control import AttitudeCommand, CascadedController, ControllerConfig, ControllerTrim, Pid, PidGains

# Disturbances, camera and vision.
from .wind import Dryden, Rng, Vibration
from .render import Camera, Ground, Renderer, gl_info
from ._core import I2AMode, I2AParams
from .vision import (I2A, I2A_FIELDS, FlowField, PreparedImage, Similarity, Snapshot, flow_px_to_rad_s, height_ratio,
                     image_to_body, loom, px_to_m, px_to_rad, rad_to_m, scale_change, Translation)

# Scenarios, results and sweeps (pandas and dask are imported only when a sweep runs).
from . import acceptance, gust_study, plotting, scenarios, sweeps, testing
from .results import SimResult
from .settings import CONDITIONS, Scenario
from .sweeps import RunSpec, local_pool, sweep

__all__ = [
    "__version__",
    # closed loop
    "ClosedLoop", "ClosedLoopConfig", "Estimate", "Event", "EventKind", "ExternalEstimate", "FrameObservation",
    "GustConvection", "HeightSource", "HorizontalSource", "LockState", "ScaleMode", "SnapshotLostAction",
    "SnapshotTrigger", "TelemetryTooLarge", "VisionLostAction", "VisionMeasurement",
    # flight dynamics
    "CONTINUOUS_STATE_NAMES", "INPUT_NAMES", "STATE_NAMES", "Controls", "Helicopter", "HelicopterParams",
    "HelicopterState", "LinearModel", "Linearization", "StateHistory", "Trim",
    # control
    "control", "tuning", "AttitudeCommand", "CascadedController", "ControllerConfig", "ControllerTrim", "Pid",
    "PidGains",
    # disturbances, camera, vision
    "Dryden", "Rng", "Vibration", "Camera", "Ground", "Renderer", "gl_info",
    "I2A", "I2A_FIELDS", "I2AMode", "I2AParams", "FlowField", "PreparedImage", "Translation", "Similarity", "Snapshot", "flow_px_to_rad_s", "height_ratio",
    "image_to_body", "loom", "px_to_m", "px_to_rad", "rad_to_m", "scale_change",
    # scenarios, results, sweeps
    "acceptance", "gust_study", "plotting", "scenarios", "sweeps", "testing", "SimResult", "CONDITIONS", "Scenario", "RunSpec",
    "local_pool", "sweep",
]


def __getattr__(name: str) -> object:
    # Names renamed in this release keep working, with a warning naming the new one.
    if name == "Shift":
        from . import vision

        return vision.__getattr__(name)
    raise AttributeError(f"module 'snaphover' has no attribute {name!r}")

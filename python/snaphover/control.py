"""Cascaded PID hover control: gains, limits and their JSON form (:ref:`model-control`).

The controller and its configuration are C++ types (``snaphover.CascadedController``,
:class:`~snaphover.control.ControllerConfig`), with their plain-data side bound with them: ``to_dict``/
``from_dict``, ``to_json``/``from_json``, ``save``/``load`` and ``ControllerConfig.default()``,
the gains the package ships (``data/controller_gains.json``, written by
``scripts/tune_gains.py``). This module adds the field lists and :func:`~snaphover.control.fly_truth`.

Channels and units (each PID's output is an offset about the hover trim):

=========  ================================  ==============================  ===============
PID        error                             derivative input                output
=========  ================================  ==============================  ===============
roll       roll command - roll (rad)         -p (gyro, rad/s)                d_lat (rad)
pitch      pitch command - pitch (rad)       -q                              d_lon (rad)
x          forward position error (m)        -forward velocity (m/s)         -pitch command
y          right position error (m)          -right velocity                 roll command
height     height error (m, up)              -climb rate (m/s)               rotor speed (rad/s)
yaw        heading error (rad)               -r (rad/s)                      -tail thrust (N)
=========  ================================  ==============================  ===============

JSON stores an unlimited (infinite) limit as ``null``. The gains are tuned by
:mod:`snaphover.tuning` (:ref:`model-itae`).

Examples
--------
>>> import snaphover as sh
>>> config = sh.ControllerConfig.default()
>>> config.height.kp > 0, config.x.output_limit > 0
(True, True)
>>> hist = sh.control.fly_truth(config, duration=1.0, offset_ned=(0.1, 0.0, 0.0))
>>> hist.status, abs(float(hist["x"][-1])) < 0.1
('ok', True)
"""
from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np
import numpy.typing as npt

from . import _core
from ._core import (
    AttitudeCommand,
    CascadedController,
    ControllerConfig,
    ControllerTrim,
    GustFeedforward,
    Pid,
    PidGains,
    RotorLoadModel,
)
from .model import Helicopter, HelicopterParams, StateHistory

__all__ = [
    "AttitudeCommand",
    "CascadedController",
    "ControllerConfig",
    "ControllerTrim",
    "GustFeedforward",
    "RotorLoadModel",
    "Pid",
    "PidGains",
    "PID_NAMES",
    "GAIN_FIELDS",
    "TRIM_FIELDS",
    "GUST_FIELDS",
    "DEFAULT_GAINS_FILE",
    "default_config",
    "fly_truth",
]

# The field lists are the C++ structs' own (their for_each_field visitors).
#: The six PIDs of :class:`~snaphover.control.ControllerConfig`, in order.
PID_NAMES = tuple(_core.ControllerConfig.pid_names())
#: The fields of :class:`~snaphover.control.PidGains`, in order.
GAIN_FIELDS = tuple(_core.PidGains.fields())
#: The fields of :class:`~snaphover.control.ControllerTrim`, in order.
TRIM_FIELDS = tuple(_core.ControllerTrim.fields())
#: The fields of :class:`~snaphover.control.GustFeedforward`, in order.
GUST_FIELDS = tuple(_core.GustFeedforward.fields())
#: The shipped gains, in the package's data folder (read by ``ControllerConfig.default()``).
DEFAULT_GAINS_FILE = "controller_gains.json"


def fly_truth(
    config: Optional[ControllerConfig] = None,
    duration: float = 5.0,
    *,
    offset_ned: Sequence[float] = (0.0, 0.0, 0.0),
    height: float = _core.HOVER_HEIGHT,
    yaw: float = 0.0,
    yaw_offset: float = 0.0,
    wind: Optional[npt.ArrayLike] = None,
    w20: Optional[float] = None,
    seed: int = 0,
    outer_period: Optional[float] = None,
    position_feedback: bool = True,
    params: Optional[HelicopterParams] = None,
    dt: Optional[float] = None,
) -> StateHistory:
    """Fly the nonlinear helicopter under the cascaded controller with truth feedback.

    The closed loop (``snaphover.ClosedLoop``) in its truth mode: camera off, truth height and
    horizontal position, no IMU noise, no vibration; the whole run one C++ call. The helicopter
    starts in its hover trim at ``height`` and heading ``yaw``, displaced by ``offset_ned`` and
    ``yaw_offset`` from the target (the trim point and heading ``yaw``), with the delay line
    full of the trim controls.

    Parameters
    ----------
    config : snaphover.ControllerConfig, optional
        The gains (default: the shipped ones); its trim is replaced by the model's.
    duration : float, default 5
        Simulated time, s (> 0).
    offset_ned : sequence of float, default (0, 0, 0)
        (3,) start offset from the target, NED, m.
    height : float, default 1
        Target (and trim) height, m.
    yaw : float, default 0
        Target heading, rad.
    yaw_offset : float, default 0
        Start heading offset from ``yaw``, rad.
    wind : array_like, optional
        (n, 3) per-step or (3,) constant wind, NED, m/s (n = duration / dt).
    w20 : float, optional
        Dryden turbulence instead: ``snaphover.Dryden(w20, height, seed=seed)``, drawn by the
        closed loop.
    seed : int, default 0
        Seed of the turbulence.
    outer_period : float, optional
        Period of the outer loop, s: a whole number of dynamics steps (default: the closed
        loop's frame period, 0.02).
    position_feedback : bool, default True
        False: velocity damping only.
    params : snaphover.HelicopterParams, optional
        The vehicle (default: the default one).
    dt : float, optional
        Dynamics step, s (default 0.001).

    Returns
    -------
    snaphover.StateHistory
        n + 1 rows; ``finite`` False if it diverged, and ``status`` says why ("ok", a
        non-finite state, ground contact, a tilt beyond 1 rad or a fly-away beyond 20 m).

    Raises
    ------
    ValueError
        For a bad duration, offset, wind (or both ``wind`` and ``w20``) or outer period.
    """
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be positive and finite, got {duration!r}")
    offset = np.asarray(offset_ned, dtype=float)
    if offset.shape != (3,) or not np.all(np.isfinite(offset)):
        raise ValueError(f"offset_ned must be 3 finite numbers, got {offset_ned!r}")
    if not math.isfinite(yaw_offset):
        raise ValueError(f"yaw_offset must be finite, got {yaw_offset!r}")
    if wind is not None and w20 is not None:
        raise ValueError("give either wind or w20, not both")
    heli = Helicopter(params, dt)
    dt = heli.dt
    if outer_period is None:  # the closed loop's frame period
        outer_period = 1.0 / _core.ClosedLoopConfig().frame_rate
    ratio = float(outer_period) / dt if math.isfinite(outer_period) and outer_period > 0 else math.nan
    if not (math.isfinite(ratio) and abs(ratio - round(ratio)) <= 1e-9 and round(ratio) >= 1):
        raise ValueError(f"outer_period must be a whole number of dynamics steps (dt = {dt}), got {outer_period!r}")
    steps_per_frame = int(round(ratio))
    n = int(round(duration / dt))
    frames = max(1, -(-n // steps_per_frame))  # whole outer periods covering the n steps
    if wind is not None:
        wind = np.asarray(wind, dtype=float)
        if not (wind.shape == (3,) or wind.shape == (n, 3)):
            raise ValueError(f"wind_ned must have shape (3,) or (n, 3) with n = {n}, got {wind.shape}")
        if not np.all(np.isfinite(wind)):
            raise ValueError("wind_ned must be finite")
        if wind.ndim == 2 and frames * steps_per_frame > n:  # steps run past n (not returned)
            wind = np.vstack([wind, np.repeat(wind[-1:], frames * steps_per_frame - n, axis=0)])

    trim = heli.trim_hover(float(height), float(yaw))
    config = (ControllerConfig.default() if config is None else config).with_trim(trim, heli.linearize(trim), heli.params)
    c = _core.ClosedLoopConfig()
    c.dt = dt
    c.frame_rate = 1.0 / (steps_per_frame * dt)
    c.duration = frames * steps_per_frame * dt
    c.helicopter = heli.params
    c.initial_height = float(height) - offset[2]  # NED: +z is down
    c.initial_yaw = float(yaw) + float(yaw_offset)
    c.initial_position_ne = offset[:2]
    c.height_target = float(height)
    c.climb_rate = 0.0
    c.camera_enabled = False
    c.horizontal_source = _core.HorizontalSource.truth
    c.height_source = _core.HeightSource.truth
    c.vibration_enabled = False
    c.wind_enabled = w20 is not None
    if w20 is not None:
        from .wind import Dryden

        c.wind = Dryden(w20=float(w20), height=float(height), seed=seed).params
    c.wind_series = wind
    c.controller = config
    c.controller_trim_from_model = False  # config carries the model's trim and feedforward
    events = [_core.Event(0.0, _core.EventKind.yaw_reference, float(yaw))]
    if not position_feedback:
        events.append(_core.Event(0.0, _core.EventKind.position_feedback, 0.0))
    c.events = events
    c.overlap_render = False
    c.record_dynamics = False
    c.record_states = True
    loop = _core.ClosedLoop(c)
    loop.run()
    data = loop.state_history[: n + 1]
    hist = StateHistory(dt * np.arange(data.shape[0]), data, n)
    hist.status = loop.status
    if loop.diverged:
        hist.finite = False
    return hist


def default_config() -> ControllerConfig:
    """The shipped (ITAE-tuned) controller configuration, ``ControllerConfig.default()``."""
    return ControllerConfig.default()

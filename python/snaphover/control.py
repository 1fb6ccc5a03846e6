"""Cascaded PID hover control: gains, limits and their JSON form.

The controller itself runs in C++ (``snaphover.CascadedController``); this module adds the
plain-data side of :class:`ControllerConfig`: ``to_dict``/``from_dict``, ``to_json``/
``from_json``, ``save``/``load`` and :func:`default_config`, the gains the package ships
(``data/controller_gains.json``, written by ``scripts/tune_gains.py``).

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

JSON stores an unlimited (infinite) limit as ``null``.
"""
from __future__ import annotations

import json
import math
import os
from importlib import resources
from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as np

from . import _checks, _core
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
PID_NAMES = tuple(_core.ControllerConfig.pid_names())
GAIN_FIELDS = tuple(_core.PidGains.fields())
TRIM_FIELDS = tuple(_core.ControllerTrim.fields())
GUST_FIELDS = tuple(_core.GustFeedforward.fields())
_GUST_SWITCHES = ("yaw", "height")
_LIMIT_FIELDS = ("integral_limit", "output_limit")
DEFAULT_GAINS_FILE = "controller_gains.json"

PathLike = Union[str, "os.PathLike[str]"]


def _number(value: Any, field: str, allow_null: bool) -> float:
    """A gain from JSON: a number (_checks.number), or null for a limit, meaning none (inf)."""
    if value is None and allow_null:
        return math.inf
    if value is None:
        raise ValueError(f"{field} must be a number, got None (null is only for limits)")
    return _checks.number(field, value)


def _gains_to_dict(gains: PidGains) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for field in GAIN_FIELDS:
        value = getattr(gains, field)
        out[field] = None if (field in _LIMIT_FIELDS and math.isinf(value)) else value
    return out


def _gains_from_dict(data: Mapping[str, Any], name: str) -> PidGains:
    if not isinstance(data, Mapping):
        raise ValueError(f"ControllerConfig.{name} must be a mapping of gains, got {data!r}")
    unknown = set(data) - set(GAIN_FIELDS)
    if unknown:
        raise ValueError(f"ControllerConfig.{name}: unknown field(s) {sorted(unknown)}; expected {GAIN_FIELDS}")
    gains = PidGains()
    for field in GAIN_FIELDS:
        if field in data:
            value = _number(data[field], f"ControllerConfig.{name}.{field}", field in _LIMIT_FIELDS)
            try:
                setattr(gains, field, value)
            except ValueError as err:  # re-raise with the full field path
                raise ValueError(str(err).replace("PidGains.", f"ControllerConfig.{name}.")) from None
    return gains


def _to_dict(self: ControllerConfig) -> Dict[str, Any]:
    """The configuration as plain JSON-ready data (infinite limits as None)."""
    out: Dict[str, Any] = {name: _gains_to_dict(getattr(self, name)) for name in PID_NAMES}
    out["trim"] = {field: getattr(self.trim, field) for field in TRIM_FIELDS}
    out["gust"] = {field: getattr(self.gust, field) for field in GUST_FIELDS}
    out["rotor_command_lag"] = self.rotor_command_lag
    return out


def _section_from_dict(section: Any, data: Any, name: str, fields: Sequence[str], switches: Sequence[str] = ()) -> Any:
    """``section`` (a bound struct: ControllerTrim, GustFeedforward) with the fields in ``data``
    set: numbers, or true/false for the ``switches``; unknown fields raise ValueError."""
    if not isinstance(data, Mapping):
        raise ValueError(f"ControllerConfig.{name} must be a mapping, got {data!r}")
    unknown = set(data) - set(fields)
    if unknown:
        raise ValueError(f"ControllerConfig.{name}: unknown field(s) {sorted(unknown)}; expected {tuple(fields)}")
    for field in fields:
        if field not in data:
            continue
        value = data[field]
        if field in switches:
            if not isinstance(value, bool):
                raise ValueError(f"ControllerConfig.{name}.{field} must be true or false, got {value!r}")
            setattr(section, field, value)
        else:
            setattr(section, field, _number(value, f"ControllerConfig.{name}.{field}", False))
    return section


def _from_dict(cls: type, data: Mapping[str, Any]) -> ControllerConfig:
    """Builds a configuration from :meth:`to_dict` data. Missing PIDs or fields keep the C++
    built-in defaults; unknown keys, NaN or negative gains and limits raise ValueError naming
    the field."""
    if not isinstance(data, Mapping):
        raise ValueError(f"ControllerConfig data must be a mapping, got {type(data).__name__}")
    unknown = set(data) - set(PID_NAMES) - {"trim", "gust", "rotor_command_lag", "comment", "provenance"}
    if unknown:
        raise ValueError(f"ControllerConfig: unknown key(s) {sorted(unknown)}; "
                         f"expected {PID_NAMES + ('trim', 'gust', 'rotor_command_lag')}")
    config = cls()
    for name in PID_NAMES:
        if name in data:
            _gains_from_dict(data[name], name)  # checks the type and unknown fields first
            base = _gains_to_dict(getattr(config, name))
            base.update(data[name])
            setattr(config, name, _gains_from_dict(base, name))
    if "trim" in data:
        config.trim = _section_from_dict(config.trim, data["trim"], "trim", TRIM_FIELDS)
    if "gust" in data:
        config.gust = _section_from_dict(config.gust, data["gust"], "gust", GUST_FIELDS, switches=_GUST_SWITCHES)
    if "rotor_command_lag" in data:
        config.rotor_command_lag = _number(data["rotor_command_lag"], "ControllerConfig.rotor_command_lag", False)
    config.validate()
    return config


def _to_json(self: ControllerConfig, indent: int = 2) -> str:
    """The configuration as JSON text (strict JSON: infinite limits are null)."""
    return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def _from_json(cls: type, text: str) -> ControllerConfig:
    """Parses :meth:`to_json` text."""
    try:
        data = json.loads(text, parse_constant=lambda c: float(c))
    except json.JSONDecodeError as err:
        raise ValueError(f"ControllerConfig JSON is malformed: {err}") from None
    return cls.from_dict(data)


def _save(self: ControllerConfig, path: PathLike) -> None:
    """Writes :meth:`to_json` to ``path``."""
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(self.to_json() + "\n")


def _load(cls: type, path: PathLike) -> ControllerConfig:
    """Reads a configuration written by :meth:`save`."""
    with open(path, encoding="utf-8") as handle:
        return cls.from_json(handle.read())


def _default(cls: type) -> ControllerConfig:
    """The shipped (ITAE-tuned) gains from ``snaphover/data/controller_gains.json``."""
    text = resources.files("snaphover").joinpath("data", DEFAULT_GAINS_FILE).read_text(encoding="utf-8")
    return cls.from_json(text)


def _eq(self: ControllerConfig, other: object) -> bool:
    if not isinstance(other, ControllerConfig):
        return NotImplemented
    return self.to_dict() == other.to_dict()


def _repr(self: ControllerConfig) -> str:
    parts = ", ".join(f"{name}={getattr(self, name)!r}" for name in PID_NAMES)
    return f"ControllerConfig({parts})"


def _copy(self: ControllerConfig) -> ControllerConfig:
    return ControllerConfig.from_dict(self.to_dict())


def _gains_eq(self: PidGains, other: object) -> bool:
    if not isinstance(other, PidGains):
        return NotImplemented
    return all(getattr(self, f) == getattr(other, f) for f in GAIN_FIELDS)


def _config_from_dict(data: Mapping[str, Any]) -> ControllerConfig:
    """Module-level constructor for pickling."""
    return ControllerConfig.from_dict(data)


def _gains_from_fields(values) -> PidGains:
    """Module-level constructor for pickling."""
    return PidGains(*values)


PidGains.__reduce__ = lambda self: (_gains_from_fields, (tuple(getattr(self, f) for f in GAIN_FIELDS),))
ControllerConfig.__reduce__ = lambda self: (_config_from_dict, (self.to_dict(),))
PidGains.__eq__ = _gains_eq
PidGains.__hash__ = None
PidGains.to_dict = _gains_to_dict
ControllerConfig.to_dict = _to_dict
ControllerConfig.from_dict = classmethod(_from_dict)
ControllerConfig.to_json = _to_json
ControllerConfig.from_json = classmethod(_from_json)
ControllerConfig.save = _save
ControllerConfig.load = classmethod(_load)
ControllerConfig.default = classmethod(_default)
ControllerConfig.copy = _copy
ControllerConfig.__copy__ = _copy
ControllerConfig.__deepcopy__ = lambda self, memo: _copy(self)
ControllerConfig.__eq__ = _eq
ControllerConfig.__hash__ = None
ControllerConfig.__repr__ = _repr


def _trim_from_model(cls: type, trim, linearization=None, params=None) -> ControllerTrim:
    """The controller's operating point from a model trim (``Helicopter.trim_hover()``) and the
    yaw feedforward that fits the model's drivetrain: the closed loop's own mapping,
    ``ControllerTrim::from_model`` in C++ (``cpp/control/cascaded.hpp``): the trim's attitude,
    cyclic, rotor-speed and tail-thrust commands; ``tail_per_rotor_speed`` = the steady tail
    thrust per rad/s of rotor-speed command from the linearisation; the lead-lag
    ``(1 + tail_rotor_tau s)/(1 + rotor_speed_tau s)``; and for the dc_motor drivetrain the
    spin-up reaction ``tail_feedforward_inertia = rotor_inertia / tail_arm``.

    ``params``: the model's :class:`HelicopterParams` (default: the default vehicle);
    ``linearization``: ``Helicopter(params).linearize(trim)`` (computed when not given)."""
    from .model import Helicopter

    del cls
    params = _core.HelicopterParams() if params is None else params
    if linearization is None:
        linearization = Helicopter(params).linearize(trim)
    return ControllerTrim._from_model(params, trim, np.asarray(linearization.A), np.asarray(linearization.B))


def _with_trim(self: ControllerConfig, trim, linearization=None, params=None) -> ControllerConfig:
    """A copy whose outputs are offsets about ``trim`` (a model ``Trim`` or a ControllerTrim;
    ``linearization`` and ``params`` as for :meth:`ControllerTrim.from_trim`)."""
    out = self.copy()
    out.trim = trim if isinstance(trim, ControllerTrim) else ControllerTrim.from_trim(trim, linearization, params)
    return out


ControllerTrim.from_trim = classmethod(_trim_from_model)
ControllerTrim.__repr__ = lambda self: "ControllerTrim(" + ", ".join(f"{f}={getattr(self, f)!r}" for f in TRIM_FIELDS) + ")"
ControllerConfig.with_trim = _with_trim


def fly_truth(
    config: Optional[ControllerConfig] = None,
    duration: float = 5.0,
    *,
    offset_ned: Sequence[float] = (0.0, 0.0, 0.0),
    height: float = _core.HOVER_HEIGHT,
    yaw: float = 0.0,
    yaw_offset: float = 0.0,
    wind=None,
    w20: Optional[float] = None,
    seed: int = 0,
    outer_period: Optional[float] = None,
    position_feedback: bool = True,
    params=None,
    dt: Optional[float] = None,
):
    """Flies the nonlinear helicopter under the cascaded controller with truth feedback
    (no camera): the closed loop ``sim::ClosedLoop`` in its truth mode (camera off, truth
    height and horizontal position, no IMU noise, no vibration), the whole run one C++ call.

    The helicopter starts in its hover trim at ``height`` and heading ``yaw``, displaced by
    ``offset_ned`` (m) and ``yaw_offset`` (rad) from the target (the trim point and heading
    ``yaw``), with the delay line full of the trim
    controls. ``config`` defaults to the shipped gains; its trim is replaced by the model's.
    The outer loop runs every ``outer_period`` (the closed loop's frame period).
    Wind: ``wind`` an (n, 3) NED array or a (3,) constant (m/s), or ``w20`` for Dryden
    turbulence (``snaphover.Dryden(w20, height, seed=seed)``, drawn by the closed loop).
    Returns the model's :class:`~snaphover.model.StateHistory` (n + 1 rows; ``finite`` False
    if it diverged, then ``status`` says why: a non-finite state, ground contact, a tilt
    beyond 1 rad or a fly-away beyond 20 m).
    """
    from .model import Helicopter, StateHistory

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
    """The shipped (ITAE-tuned) controller configuration."""
    return ControllerConfig.default()

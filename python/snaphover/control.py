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
from typing import Any, Dict, Mapping, Union

from ._core import AttitudeCommand, CascadedController, ControllerConfig, ControllerTrim, Pid, PidGains

__all__ = [
    "AttitudeCommand",
    "CascadedController",
    "ControllerConfig",
    "ControllerTrim",
    "Pid",
    "PidGains",
    "PID_NAMES",
    "GAIN_FIELDS",
    "TRIM_FIELDS",
    "DEFAULT_GAINS_FILE",
    "default_config",
]

PID_NAMES = ("roll", "pitch", "x", "y", "height", "yaw")
GAIN_FIELDS = ("kp", "ki", "kd", "tau_d", "integral_limit", "output_limit")
TRIM_FIELDS = ("roll", "pitch", "d_lon", "d_lat", "rotor_speed", "tail_thrust")
_LIMIT_FIELDS = ("integral_limit", "output_limit")
DEFAULT_GAINS_FILE = "controller_gains.json"

PathLike = Union[str, "os.PathLike[str]"]


def _number(value: Any, field: str, allow_null: bool) -> float:
    if value is None and allow_null:
        return math.inf
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{field} must be a number{' or null' if allow_null else ''}, got {value!r}")
    return float(value)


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
    return out


def _from_dict(cls: type, data: Mapping[str, Any]) -> ControllerConfig:
    """Builds a configuration from :meth:`to_dict` data. Missing PIDs or fields keep the C++
    built-in defaults; unknown keys, NaN or negative gains and limits raise ValueError naming
    the field."""
    if not isinstance(data, Mapping):
        raise ValueError(f"ControllerConfig data must be a mapping, got {type(data).__name__}")
    unknown = set(data) - set(PID_NAMES) - {"trim", "comment", "provenance"}
    if unknown:
        raise ValueError(f"ControllerConfig: unknown key(s) {sorted(unknown)}; expected {PID_NAMES + ('trim',)}")
    config = cls()
    for name in PID_NAMES:
        if name in data:
            _gains_from_dict(data[name], name)  # checks the type and unknown fields first
            base = _gains_to_dict(getattr(config, name))
            base.update(data[name])
            setattr(config, name, _gains_from_dict(base, name))
    if "trim" in data:
        trim_data = data["trim"]
        if not isinstance(trim_data, Mapping):
            raise ValueError(f"ControllerConfig.trim must be a mapping, got {trim_data!r}")
        unknown = set(trim_data) - set(TRIM_FIELDS)
        if unknown:
            raise ValueError(f"ControllerConfig.trim: unknown field(s) {sorted(unknown)}; expected {TRIM_FIELDS}")
        trim = config.trim
        for field in TRIM_FIELDS:
            if field in trim_data:
                setattr(trim, field, _number(trim_data[field], f"ControllerConfig.trim.{field}", False))
        config.trim = trim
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


def default_config() -> ControllerConfig:
    """The shipped (ITAE-tuned) controller configuration."""
    return ControllerConfig.default()

"""The unit, accepted range and meaning of every setting of the settings language
(:class:`snaphover.settings.Scenario`), for the docs' table of settings (docs/guide/settings.md,
written at build time by docs/_ext/snaphover_docs.py from :func:`setting_rows`).

The one home of each fact:

* a setting's meaning is its property's docstring in the bindings, except where that is empty or
  only the unit: then :data:`FIELDS` gives it (``meaning``);
* the units and ranges of :class:`HelicopterParams`' physical fields are C++'s
  (``HelicopterParams.ranges()``); every other unit and range is in :data:`FIELDS`;
* the type (real, integer, switch, one of an enumeration's names, vector) and the defaults come
  from the config itself: the scenarios' values.

A range is an interval, ``[a, b]``, ``(a, b)``, ``[a, b)`` or ``(a, b]``, whose ends are numbers,
``inf`` (``[0, inf]``: infinity allowed, meaning no limit) or another field's name
(``[0, levels]``), optionally followed by a note (``(0, inf), above min_height``); or a list of
names (``dc_motor, ideal``); or free text for what is no number (a texture, an event list).
tests/test_setting_info.py holds every interval to the C++ validation: a value beyond an end is
refused, and every field of the config has an entry here and only one.
"""
from __future__ import annotations

import math
import re
import warnings
from typing import Any, Dict, Iterator, List, NamedTuple, Optional, Sequence, Tuple

import numpy as np


class Info(NamedTuple):
    """What the table says of one field beyond its type and default."""

    unit: str = ""     #: SI unit; "" for counts, switches, names and pure numbers
    range: str = ""    #: the accepted values (see the module docstring); "" where the type says it
    meaning: str = ""  #: only where the bindings' docstring is empty or only the unit


#: Struct-valued fields: the group their fields are listed in, and what the group is.
STRUCTS: Dict[str, str] = {
    "HelicopterParams": "The vehicle: the Revolutor H-610 as modelled (the model page, The H-610 and its "
                        "parameters, says which values are assumed).",
    "DrydenParams": "Dryden turbulence (wind_enabled) and the mean wind; the run's seed seeds the gusts.",
    "VibrationParams": "Rotor vibration of the camera (vibration_enabled): once per revolution, applied to the pose "
                       "the camera is rendered from, never to the dynamics.",
    "ImuParams": "The inertial sensors: truth plus a constant bias and white noise (standard deviation per "
                 "sample); the run's seed seeds the noise.",
    "RenderSettings": "How the camera's images are rendered.",
    "I2AParams": "The two I2A engines: flow.* (frame-to-frame optic flow and loom) and snapshot.* (displacement and "
                 "scale change against the snapshot). flow.mode, snapshot.mode and i2a_mode replace every field "
                 "with the paper's or the accurate preset.",
    "HeightFilterParams": "The 3D snapshot height filter (paper eq 14-15).",
    "VelocityFilterParams": "The IMU-aided flow velocity the outer loop damps on.",
    "LockParams": "The lock check of every snapshot registration (a failed check is re-registered, else the "
                  "snapshot is lost: snapshot_lost_action).",
    "ControllerConfig": "The cascaded PID controller (gains: the gains shortcut sets all of them).",
    "PidGains": "One PID per loop, its output an offset about the trim: x and y (position error, m, to a pitch "
                "or roll command, rad), height (m to rotor speed, rad/s), yaw (heading, rad, to tail thrust, N), "
                "roll and pitch (attitude, rad, to cyclic, rad). Gains in output units per error unit.",
    "ControllerTrim": "The hover operating point the controller's outputs are offsets about; set from the "
                      "model's trim at build unless controller_trim_from_model is false.",
    "GustFeedforward": "Feedforward of the measured gust load onto the rotor speed and the tail thrust.",
}

_ANY = "(-inf, inf)"
_POS = "(0, inf)"
_NONNEG = "[0, inf)"
_LIMIT = "(0, inf]"      # a limit: positive, inf = none
_PIDLIMIT = "[0, inf]"   # a PID bound: non-negative, inf = none
_FINITE = "finite"
_SIDE = "[1, 16384]"     # I2A sizes (px); 16384 px: the largest image side

#: Every field of the config, by struct type, in the order the table lists them. A struct-valued
#: field (its type in :data:`STRUCTS`) stands where its fields are listed.
FIELDS: Dict[str, Dict[str, Info]] = {
    "ClosedLoopConfig": {
        # Timing
        "duration": Info("s", "(0, 86400]"),
        "dt": Info("s", "(0, inf), 1 / (dt frame_rate) a whole number <= 1e6"),
        "frame_rate": Info("Hz", "(0, 1000]"),
        # Vehicle and initial condition
        "helicopter": Info(),
        "initial_height": Info("m", "(0, inf), above min_height"),
        "initial_yaw": Info("rad", _ANY),
        "initial_velocity_ned": Info("m/s", _FINITE),
        "initial_position_ne": Info("m", _FINITE),
        # Disturbances
        "wind_enabled": Info(),
        "wind": Info(),
        "wind_series": Info("m/s", "finite; 0 rows, 1 row or at least one a dynamics step"),
        "vibration_enabled": Info(),
        "vibration": Info(),
        "imu": Info(),
        # Camera and ground
        "camera_enabled": Info(),
        "camera_width": Info("px", "[16, inf), at least what the flow and snapshot settings need"),
        "camera_height": Info("px", "[16, inf), at least what the flow and snapshot settings need"),
        "camera_fov": Info("rad", "1 to 150 deg (0.01745 to 2.618 rad)"),
        "texture": Info("", "uint8 (rows, cols) or (rows, cols, 3), sides <= 16384"),
        "metres_per_texel": Info("m", _POS),
        "render": Info(),
        # Vision
        "flow": Info(),
        "snapshot": Info(),
        "derotate": Info(),
        "use_similarity": Info(),
        "flow_similarity": Info(),
        "flow_field_level": Info("", "-1 (auto) or [0, flow.levels]"),
        # Estimation
        "horizontal_source": Info(),
        "height_source": Info(),
        "scale_mode": Info(),
        "assumed_height": Info("m", _POS),
        "height_filter": Info(),
        "velocity_filter": Info(),
        # Events
        "velocity_feedback_time": Info("s", _NONNEG),
        "snapshot_trigger": Info(),
        "snapshot_time": Info("s", _NONNEG),
        "snapshot_threshold": Info("m/s", _POS),
        "snapshot_delay": Info("s", _NONNEG),
        "position_feedback_after_snapshot": Info(),
        "resnapshot_px": Info("px", _NONNEG),
        "resnapshot_scale": Info("", "[0, 1)"),
        "snapshot_lock": Info(),
        "snapshot_lost_action": Info(),
        "events": Info("", "times >= 0 s; a height target > 0 m, a dropout >= 0 s"),
        # References
        "height_target": Info("m", _POS),
        "climb_rate": Info("m/s", _NONNEG),
        # Control
        "controller": Info(),
        "controller_trim_from_model": Info(),
        # Divergence: the run stops with a readable status
        "max_vision_gap": Info("s", _POS),
        "vision_lost_action": Info(),
        "min_height": Info("m", "[0, inf), below initial_height"),
        "max_attitude": Info("rad", "(0, 1.5)"),
        "max_distance": Info("m", _POS),
        # Performance and output
        "overlap_render": Info(),
        "record_dynamics": Info(),
        "record_dynamics_every": Info("", "[1, inf)"),
        "max_telemetry_bytes": Info("bytes", "[-1, inf), -1: half the memory available, 0: no limit"),
        "record_states": Info(),
        "record_frames": Info("", _NONNEG),
    },
    "HelicopterParams": {  # the physical fields' units and ranges: HelicopterParams.ranges()
        "mass": Info(),
        "gravity": Info(),
        "air_density": Info(),
        "skid_half_length": Info(),
        "skid_half_width": Info(),
        "blade_pitch": Info("rad", "(-0.5, 0.5)"),
        "drivetrain": Info("", "dc_motor, ideal"),
        "delay_rotor_and_tail": Info(),
        "cyclic_limit": Info("rad", _LIMIT),
        "cyclic_rate_limit": Info("rad/s", _LIMIT),
        "rotor_speed_min": Info("rad/s", "[0, inf), below rotor_speed_max"),
        "rotor_speed_max": Info("rad/s", "(0, inf], above rotor_speed_min"),
        "rotor_speed_rate_limit": Info("rad/s^2", _LIMIT),
        "tail_thrust_limit": Info("N", _LIMIT),
        "tail_thrust_rate_limit": Info("N/s", _LIMIT),
        "aerodynamics": Info(),
        "ground_contact": Info(),
    },
    "DrydenParams": {
        "w20": Info("m/s", _NONNEG),
        "mean_wind_ned": Info("m/s", _FINITE),
        "height": Info("m", "[-inf, 304.8], <= 0: initial_height"),
        "min_model_height": Info("m", "[0, 304.8]"),
        "airspeed": Info("m/s", _NONNEG),
        "convection": Info(),
        "airspeed_floor": Info("m/s", "(0, 1000], with convection airspeed"),
        "span": Info("m", "[-inf, inf), <= 0: the rotor diameter"),
        "horizontal_gusts": Info(),
        "vertical_gusts": Info(),
    },
    "VibrationParams": {
        "horizontal_accel": Info("m/s^2", _NONNEG),
        "vertical_accel": Info("m/s^2", _NONNEG),
        "frequency_hz": Info("Hz", _NONNEG),
        "horizontal_phase": Info("rad", _ANY),
        "vertical_phase": Info("rad", _ANY),
    },
    "ImuParams": {
        "attitude_noise": Info("rad", _NONNEG),
        "gyro_noise": Info("rad/s", _NONNEG),
        "accel_noise": Info("m/s^2", _NONNEG),
        "attitude_bias": Info("rad", _FINITE),
        "gyro_bias": Info("rad/s", _FINITE),
        "accel_bias": Info("m/s^2", _FINITE),
    },
    "RenderSettings": {
        "backend": Info("", "'', auto, cpu, osmesa, egl, egl-gpu"),
        "threads": Info("", "[1, 64]"),
    },
    "I2AParams": {
        "mode": Info("", ""),
        "prefilter": Info("px", _SIDE),
        "fine_prefilter": Info("px", "[0, prefilter]"),
        "patch": Info("px", _SIDE),
        "shift": Info("px", _SIDE),
        "grid": Info("", _SIDE),
        "levels": Info("", "[0, 10]"),
        "finest_level": Info("", "[0, levels]"),
        "search_radius": Info("px", "[0, 256]"),
        "max_iterations": Info("", "[1, 1000]"),
        "tolerance": Info("px", _POS),
        "refine_shift": Info("px", _SIDE),
        "row_stride": Info("", _SIDE),
        "min_gradient": Info("1/px", _NONNEG),
        "min_eigen_ratio": Info("", "[0, 1)"),
    },
    "HeightFilterParams": {
        "alpha": Info("", "[0, 1]"),
        "beta": Info("", "[0, 1]"),
        "loom_scale_by_estimate": Info(),
    },
    "VelocityFilterParams": {
        "gain": Info("", "[0, 1]"),
    },
    "LockParams": {
        "enabled": Info(),
        "min_correlation": Info("", "(-1, 1)"),
        "min_overlap": Info("", "(0, 1]"),
        "level": Info("", "[0, 10]"),
        "wide_search_radius": Info("px", "[1, inf)"),
    },
    "ControllerConfig": {
        "x": Info(), "y": Info(), "height": Info(), "yaw": Info(), "roll": Info(), "pitch": Info(),
        "trim": Info(),
        "gust": Info(),
        "rotor_command_lag": Info("s", "[0, trim.tail_feedforward_lead]"),
    },
    "PidGains": {
        "kp": Info("output/error", _NONNEG),
        "ki": Info("output/(error s)", _NONNEG),
        "kd": Info("output s/error", _NONNEG),
        "tau_d": Info("s", _NONNEG),
        "integral_limit": Info("output", _PIDLIMIT),
        "output_limit": Info("output", _PIDLIMIT),
    },
    "ControllerTrim": {
        "roll": Info("rad", _ANY),
        "pitch": Info("rad", _ANY),
        "d_lon": Info("rad", _ANY),
        "d_lat": Info("rad", _ANY),
        "rotor_speed": Info("rad/s", _POS),
        "tail_thrust": Info("N", _NONNEG),
        "tail_per_rotor_speed": Info("N s/rad", _ANY),
        "tail_feedforward_tau": Info("s", _NONNEG),
        "tail_feedforward_lead": Info("s", "[0, inf), 0 when tail_feedforward_tau is 0"),
        "tail_feedforward_inertia": Info("N s^2/rad", "[0, inf), 0 when tail_feedforward_tau is 0"),
        "measured_rotor_speed": Info("rad/s", _NONNEG),
    },
    "GustFeedforward": {
        "height": Info(),
        "height_lead": Info("s", _NONNEG),
        "height_lag": Info("s", _POS),
        "yaw": Info(),
        "yaw_lead": Info("s", _NONNEG),
        "yaw_lag": Info("s", _POS),
    },
}

#: The table's sections: the top-level field each starts at (the config's fields in FIELDS order).
TOPICS: Dict[str, str] = {
    "duration": "Timing",
    "helicopter": "The vehicle",
    "initial_height": "Initial condition",
    "wind_enabled": "Disturbances and sensors",
    "camera_enabled": "Camera and ground",
    "flow": "Vision",
    "horizontal_source": "Estimation",
    "velocity_feedback_time": "Events and the snapshot",
    "height_target": "References",
    "controller": "Control",
    "max_vision_gap": "Divergence: where a run stops",
    "overlap_render": "Performance and output",
}

#: Fields that are not settings: set from the run's seed at build (seed), deprecated, or read-only.
NOT_SETTINGS = {("DrydenParams", "seed"), ("ImuParams", "seed"), ("I2AParams", "iterate")}

#: The shortcuts Scenario.set takes beside the fields (settings.py): key -> (unit, range, meaning).
SHORTCUTS: Dict[str, Info] = {
    "seed": Info("", "[0, 2^64)", "the run's seed: the Dryden gusts' (wind.seed) and, a stream derived from it, "
                                  "the IMU noise's (imu.seed)"),
    "w20": Info("m/s", _NONNEG, "wind.w20"),
    "mean_wind": Info("m/s", _FINITE, "wind.mean_wind_ned"),
    "alpha": Info("", "[0, 1]", "height_filter.alpha"),
    "beta": Info("", "[0, 1]", "height_filter.beta"),
    "texture": Info("", "an image file's path or a uint8 array", "the ground texture (default: the shipped grass "
                                                                 "photograph)"),
    "resolution": Info("px", "[16, inf)", "a square camera: camera_width and camera_height"),
    "fov_deg": Info("deg", "[1, 150]", "camera_fov in degrees"),
    "i2a_mode": Info("", "paper, accurate", "both I2A engines (flow and snapshot) to the paper's single step or "
                                            "the accurate coarse-to-fine preset, every field"),
    "flow.mode": Info("", "paper, accurate", "the flow engine alone, as i2a_mode"),
    "snapshot.mode": Info("", "paper, accurate", "the snapshot engine alone, as i2a_mode"),
    "gains": Info("", "a ControllerConfig, a JSON file's path or a dict", "the controller's gains (controller)"),
    "conditions": Info("", "spec, paper", "named conditions: spec (the model as specified, nothing changed) or "
                                          "paper (the gust conditions under which the model gives the paper's "
                                          "gust swings; settings.CONDITIONS)"),
}


# Reading the config --------------------------------------------------------------------------
def _is_leaf(value: Any) -> bool:
    return isinstance(value, (bool, int, float, str, np.ndarray, list)) or hasattr(type(value), "__members__")


def _docstring(owner: type, name: str) -> str:
    doc = getattr(getattr(owner, name, None), "__doc__", None) or ""
    return " ".join(doc.split())


def fields(config: Any, prefix: str = "") -> Iterator[Tuple[str, str, str, Any]]:
    """(dotted key, struct type name, field name, value) of every setting under ``config``, in the
    order of the struct's C++ field list where it has one (``fields()``), else of :data:`FIELDS`;
    struct-valued fields expanded where they stand, the rest last, by name."""
    owner = type(config)
    listed = getattr(owner, "fields", None)  # the C++ field list, in declaration order, where there is one
    declared = list(listed()) if callable(listed) else []
    declared += [n for n in FIELDS.get(owner.__name__, {}) if n not in declared]
    present = []
    for name in dir(config):
        if name.startswith("_") or (owner.__name__, name) in NOT_SETTINGS:
            continue
        attribute = getattr(owner, name, None)
        if isinstance(attribute, property) and attribute.fset is None:
            continue  # read-only: follows from other settings (steps_per_frame, total_frames)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            value = getattr(config, name)
        if callable(value) and not hasattr(type(value), "__members__"):
            continue
        present.append(name)
    order = [n for n in declared if n in present] + sorted(n for n in present if n not in declared)
    for name in order:
        value = getattr(config, name)
        if _is_leaf(value):
            yield prefix + name, owner.__name__, name, value
        else:
            yield from fields(value, prefix + name + ".")


def _helicopter_ranges() -> Dict[str, Tuple[float, float, str]]:
    from . import _core

    return {k: (float(v[0]), float(v[1]), str(v[2])) for k, v in _core.HelicopterParams.ranges().items()}


def info(owner: str, name: str, doc: str) -> Info:
    """The unit, range and meaning of one field: :data:`FIELDS`, the C++ ranges of the vehicle's
    physical fields, and the docstring ``doc`` where FIELDS gives no meaning."""
    declared = FIELDS.get(owner, {}).get(name, Info())
    unit, range_, meaning = declared
    if owner == "HelicopterParams" and name in _helicopter_ranges():
        lo, hi, text = _helicopter_ranges()[name]
        unit = text.split(" (")[0]
        range_ = f"[{_number(lo)}, {_number(hi)}]"
    if not meaning and unit and doc.endswith(", " + unit):  # "c, m": the unit has its column
        doc = doc[: -len(unit) - 2]
    return Info(unit, range_, meaning or doc)


def only_unit(doc: str, unit: str) -> bool:
    """Whether a docstring says nothing beyond the unit (and a vector's shape): then FIELDS
    gives the meaning."""
    return re.sub(r"\s*\(\d+,\)$", "", doc.strip()) in ("", unit)


def _number(value: float) -> str:
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return f"{value:g}"


def format_value(value: Any) -> str:
    """A setting's value as the table shows it (4 significant digits)."""
    if hasattr(type(value), "__members__"):
        return str(value.name)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return _number(value) if math.isinf(value) else f"{value:.4g}"
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, np.ndarray):
        if value.size == 0:
            return "none"
        if value.ndim == 1 and value.size <= 4:
            return "[" + ", ".join(format_value(float(v)) for v in value) + "]"
        return f"array {value.shape}"
    if isinstance(value, list):
        return "none" if not value else f"{len(value)} events"
    return repr(value)


def kind(value: Any) -> str:
    """The setting's type as the table names it."""
    if hasattr(type(value), "__members__"):
        return "one of: " + ", ".join(type(value).__members__)
    if isinstance(value, bool):
        return "switch"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "real"
    if isinstance(value, str):
        return "text"
    if isinstance(value, np.ndarray):
        if value.dtype == np.uint8:
            return "image"
        if value.ndim == 1:
            return f"vector ({value.size})"
        return f"array (n, {value.shape[1]})" if value.ndim == 2 else "array"
    if isinstance(value, list):
        return "list of Event"
    return type(value).__name__


class Row(NamedTuple):
    """One row of the docs' table of settings."""

    key: str
    group: str       #: the struct type whose field it is
    kind: str
    default: str     #: the scenarios' value, or each scenario's where they differ
    unit: str
    range: str
    meaning: str


def setting_rows(scenario_names: Optional[Sequence[str]] = None) -> List[Row]:
    """Every setting of the settings language with its type, the scenarios' defaults, unit, range
    and meaning (the docs' table); ``scenario_names``: whose defaults (default: every scenario)."""
    from . import scenarios

    names = list(scenario_names or scenarios.SCENARIOS)
    configs = [scenarios.get(n).config for n in names]
    per_scenario = [dict(((k, (o, f, v)) for k, o, f, v in fields(c))) for c in configs]
    rows = []
    for key, (owner, name, value) in per_scenario[0].items():
        doc = _docstring(type(_parent(configs[0], key)), name)
        unit, range_, meaning = info(owner, name, doc)
        values = [format_value(p[key][2]) for p in per_scenario]
        if key == "texture":
            values = ["the shipped grass photograph" if v == "none" else v for v in values]
        default = values[0] if len(set(values)) == 1 else "; ".join(f"{n}: {v}" for n, v in zip(names, values))
        rows.append(Row(key, owner, kind(value), default, unit, range_, meaning))
    return rows


def _parent(config: Any, key: str) -> Any:
    for part in key.split(".")[:-1]:
        config = getattr(config, part)
    return config


def shortcut_rows() -> List[Row]:
    """The shortcuts (:data:`SHORTCUTS`) as table rows."""
    return [Row(key, "shortcut", "", "0" if key == "seed" else "", i.unit, i.range, i.meaning)
            for key, i in SHORTCUTS.items()]


# Ranges as intervals (tests/test_setting_info.py probes them) --------------------------------
_INTERVAL = re.compile(r"^([\[(])\s*([^,\[\]()]+?)\s*,\s*([^,\[\]()]+?)\s*([\])])")


class Interval(NamedTuple):
    """An interval read from a range's text; an end is a number or another field's name."""

    low: Any
    high: Any
    low_closed: bool
    high_closed: bool


def interval(text: str) -> Optional[Interval]:
    """The interval a range's text starts with (None if it does not start with one; the
    ``-1 (auto) or [...]`` form of flow_field_level is not an interval)."""
    match = _INTERVAL.match(text.strip())
    if not match:
        return None

    def end(token: str) -> Any:
        token = token.strip()
        try:
            return float(token)
        except ValueError:
            return token

    return Interval(end(match.group(2)), end(match.group(3)), match.group(1) == "[", match.group(4) == "]")

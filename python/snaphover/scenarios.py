"""The paper's three closed-loop experiments (SPEC section 8) as ready-to-run scenarios.

>>> import snaphover as sh
>>> result = sh.scenarios.snapshot_2d(seed=1).run(progress=True)     # doctest: +SKIP
>>> result.summary()["speed_at_1s"]                                  # doctest: +SKIP

Each factory returns a :class:`Scenario`: a name, a seed and a
:class:`~snaphover._core.ClosedLoopConfig` holding every setting of the run (vehicle, initial
condition, wind, vibration, IMU, camera, texture, I2A settings, estimator, events, gains).
Override any of them by keyword, by dotted key, or on the config directly::

    s = sh.scenarios.snapshot_2d(duration=5.0, w20=3.0)
    s.set("controller.x.kp", 0.5).set("snapshot.patch", 96).set("i2a_mode", "accurate")
    s.config.camera_width = 200
    result = s.run()

Keyword and dotted keys are attribute paths into the config (``wind.w20``,
``height_filter.alpha``, ``flow.prefilter``; ``__`` may stand for ``.`` in keywords), plus
these shortcuts: ``seed``; ``w20`` (``wind.w20``); ``alpha``/``beta`` (height filter);
``texture`` (an image path or a uint8 array); ``resolution`` (square camera size, px);
``fov_deg``; ``i2a_mode`` / ``flow.mode`` / ``snapshot.mode`` (``"paper"`` or ``"accurate"``);
``gains`` (a :class:`ControllerConfig`, a JSON path or a dict). Enumerations take their names
as strings (``height_source="snapshot"``).
"""
from __future__ import annotations

import copy
import math
import pathlib
from typing import Any, Callable, Dict, Mapping, Optional, Union

import numpy as np

from . import _core
from .results import SimResult

__all__ = ["Scenario", "snapshot_2d", "snapshot_3d", "bootstrapped_takeoff", "SCENARIOS", "get"]

_ALIASES = {
    "w20": "wind.w20",
    "mean_wind": "wind.mean_wind_ned",
    "alpha": "height_filter.alpha",
    "beta": "height_filter.beta",
}


def _default_texture(metres_per_texel: float) -> np.ndarray:
    from .render import default_texture_path

    return _load_texture(default_texture_path(), metres_per_texel)


def _load_texture(path: Union[str, pathlib.Path], metres_per_texel: float = 0.002) -> np.ndarray:
    path = pathlib.Path(path)
    if not path.is_file():
        raise ValueError(f"texture file {str(path)!r} does not exist")
    return np.asarray(_core.Ground.from_image(str(path), metres_per_texel=metres_per_texel).texture)


def _parse_value(text: str) -> Any:
    """A command-line value: a Python literal if it parses as one, else the string."""
    import ast

    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        lowered = text.strip().lower()
        if lowered in ("true", "false"):
            return lowered == "true"
        return text


def _jsonable(value: Any, depth: int = 0) -> Any:
    if isinstance(value, (bool, int, str)) or value is None:
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist(), depth)
    if isinstance(value, (list, tuple)):
        return [_jsonable(v, depth + 1) for v in value]
    if hasattr(value, "__members__") and hasattr(value, "name"):  # pybind11 enum
        return value.name
    if depth > 4:
        return repr(value)
    out = {}
    for name in dir(value):
        if name.startswith("_") or name in ("texture",):
            continue
        try:
            attr = getattr(value, name)
        except Exception:  # noqa: BLE001 - a property that cannot be read is simply skipped
            continue
        if callable(attr):
            continue
        out[name] = _jsonable(attr, depth + 1)
    return out


class Scenario:
    """One closed-loop experiment: a name, a seed and a :class:`ClosedLoopConfig`.

    ``run()`` builds the C++ :class:`~snaphover._core.ClosedLoop`, runs it (in chunks of
    frames when a progress bar is asked for; the C++ call releases the GIL) and returns a
    :class:`SimResult`.
    """

    def __init__(self, name: str, config: "_core.ClosedLoopConfig", seed: int = 0, description: str = "") -> None:
        self.name = name
        self.config = config
        self.seed = int(seed)
        self.description = description
        self.texture_source = "grass.png (shipped)"
        self.loop: Optional["_core.ClosedLoop"] = None

    def __repr__(self) -> str:
        c = self.config
        return f"Scenario({self.name!r}, seed={self.seed}, duration={c.duration} s, frames={c.total_frames})"

    def copy(self) -> "Scenario":
        """An independent copy (the config is copied)."""
        other = Scenario(self.name, copy.copy(self.config), self.seed, self.description)
        other.texture_source = self.texture_source
        return other

    # Settings ------------------------------------------------------------------------------
    def set(self, key: str, value: Any) -> "Scenario":
        """Set one setting by dotted key (see the module docstring); returns self."""
        key = key.replace("__", ".")
        key = _ALIASES.get(key, key)
        c = self.config
        if key == "seed":
            self.seed = int(value)
        elif key == "texture":
            if isinstance(value, (str, pathlib.Path)):
                c.texture = _load_texture(value, c.metres_per_texel)
                self.texture_source = str(value)
            else:
                array = np.asarray(value)
                if array.dtype != np.uint8:
                    raise ValueError(f"a texture array must be uint8, got {array.dtype}")
                c.texture = array
                self.texture_source = f"array {array.shape}"
        elif key == "resolution":
            c.camera_width = c.camera_height = int(value)
        elif key == "fov_deg":
            c.camera_fov = math.radians(float(value))
        elif key in ("i2a_mode", "flow.mode", "snapshot.mode"):
            if value not in ("paper", "accurate"):
                raise ValueError(f"{key} must be 'paper' or 'accurate', got {value!r}")
            params = getattr(_core.I2AParams, value)()
            if key in ("i2a_mode", "flow.mode"):
                c.flow = params
            if key in ("i2a_mode", "snapshot.mode"):
                c.snapshot = getattr(_core.I2AParams, value)()
        elif key == "gains":
            c.controller = _controller_config(value)
        else:
            self._set_path(key, value)
        return self

    def update(self, settings: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> "Scenario":
        """Set several settings (a mapping and/or keywords); returns self."""
        for k, v in {**(settings or {}), **kwargs}.items():
            self.set(k, v)
        return self

    def _set_path(self, key: str, value: Any) -> None:
        parts = key.split(".")
        # Nested structs are reached by reference, so setting the leaf edits the config.
        target = self.config
        for i, part in enumerate(parts[:-1]):
            if not hasattr(target, part):
                raise ValueError(f"unknown setting {key!r}: {'.'.join(parts[: i + 1])!r} does not exist")
            target = getattr(target, part)
        leaf = parts[-1]
        if not hasattr(target, leaf) or callable(getattr(target, leaf)):
            raise ValueError(f"unknown setting {key!r}")
        current = getattr(target, leaf)
        if isinstance(value, str) and hasattr(type(current), "__members__"):
            members = type(current).__members__
            if value not in members:
                raise ValueError(f"{key} must be one of {sorted(members)}, got {value!r}")
            value = members[value]
        elif isinstance(current, np.ndarray):
            value = np.asarray(value, dtype=float)
            if value.shape != current.shape:
                raise ValueError(f"{key} must have shape {current.shape}, got {value.shape}")
        elif isinstance(current, bool):
            if not isinstance(value, (bool, int, np.bool_)):
                raise ValueError(f"{key} must be true or false, got {value!r}")
            value = bool(value)
        elif isinstance(current, (int, float)) and not isinstance(value, (int, float, np.number)):
            raise ValueError(f"{key} must be a number, got {value!r}")
        try:
            setattr(target, leaf, value)
        except TypeError as exc:
            raise ValueError(f"cannot set {key} to {value!r}: {exc}") from None

    def settings(self) -> Dict[str, Any]:
        """The whole configuration as JSON-serialisable nested dicts (texture by source)."""
        out = _jsonable(self.config)
        out["texture"] = self.texture_source
        out["seed"] = self.seed
        out["scenario"] = self.name
        return out

    # Running -------------------------------------------------------------------------------
    def build(self) -> "_core.ClosedLoop":
        """The C++ closed loop for this scenario, seeded (not yet run)."""
        c = copy.copy(self.config)
        c.wind.seed = self.seed
        c.imu.seed = self.seed + 1_000_003
        if c.camera_enabled and c.texture.size == 0:
            c.texture = _default_texture(c.metres_per_texel)
        return _core.ClosedLoop(c)

    def run(self, progress: bool = False, chunk_frames: int = 25,
            callback: Optional[Callable[["_core.ClosedLoop"], None]] = None) -> SimResult:
        """Run to the end (or to divergence) and return the telemetry.

        progress: show a tqdm bar (camera frames). callback: called with the loop after every
        chunk of ``chunk_frames`` frames (e.g. to switch modes from Python)."""
        loop = self.build()
        self.loop = loop
        total = loop.config.total_frames
        bar = None
        if progress:
            from tqdm.auto import tqdm

            bar = tqdm(total=total, desc=self.name, unit="frame", leave=False)
        chunk = total if (bar is None and callback is None) else max(1, int(chunk_frames))
        try:
            while not loop.finished:
                n = loop.run(chunk)
                if bar is not None:
                    bar.update(n)
                if callback is not None:
                    callback(loop)
        finally:
            if bar is not None:
                bar.close()
        return result_from_loop(loop, self.name, self.seed, self.settings())


def result_from_loop(loop: "_core.ClosedLoop", scenario: str, seed: int, config: Mapping[str, Any]) -> SimResult:
    """The :class:`SimResult` of a (finished or stopped) :class:`ClosedLoop`."""
    arrays = loop.telemetry()
    config = dict(config)
    config["timing"] = dict(loop.timing)
    return SimResult(arrays, status=loop.status, scenario=scenario, snapshot_time=loop.snapshot_time,
                     seed=seed, config=config)


def _controller_config(value: Any) -> "_core.ControllerConfig":
    from . import control

    if isinstance(value, _core.ControllerConfig):
        return value
    if isinstance(value, (str, pathlib.Path)):
        return control.ControllerConfig.load(value)
    if isinstance(value, Mapping):
        return control.ControllerConfig.from_dict(value)
    raise ValueError(f"gains must be a ControllerConfig, a JSON path or a dict, got {type(value).__name__}")


#: Scenario gains on top of the shipped (ITAE, linear-model) gains, as dotted keys: data written by
#: ``scripts/tune_scenario_gains.py`` to ``data/scenario_gains.json`` (its docstring says how they
#: are found). In short: the longitudinal ITAE position gains on both axes with a 0.15 rad tilt
#: limit (from 2 m/s with the camera in the loop the shipped outer loop saturates the tilt and
#: the rotation-induced flow feeds back into the attitude loop); the yaw and height PIDs and the
#: rotor-load gust feedforward's yaw lead and lag (control/rotor_load.hpp) searched by
#: Nelder-Mead on truth-feedback hovers in W20 = 5 m/s gusts; the gust feedforward's thrust
#: correction off (with the DC-motor drivetrain its fast rotor-speed corrections yaw the
#: fuselage by the reaction I_r Omega').
SCENARIO_GAINS_FILE = "scenario_gains.json"


def _load_scenario_gains() -> Dict[str, Any]:
    import json
    from importlib import resources

    text = resources.files("snaphover").joinpath("data", SCENARIO_GAINS_FILE).read_text(encoding="utf-8")
    return dict(json.loads(text)["gains"])


SCENARIO_GAINS: Dict[str, Any] = _load_scenario_gains()


def with_gains(config: "_core.ControllerConfig", gains: Mapping[str, Any]) -> "_core.ControllerConfig":
    """A copy of ``config`` with ``gains`` applied: dotted keys into its PIDs and sections
    (``"yaw.kp"``, ``"gust.yaw_lead"``) or its own fields (``"rotor_command_lag"``)."""
    out = config.copy()
    for key, value in gains.items():
        *path, field = key.split(".")
        target = getattr(out, path[0], None) if len(path) == 1 else (out if not path else None)
        if target is None or not hasattr(target, field) or callable(getattr(target, field)):
            raise ValueError(f"unknown controller setting {key!r}")
        setattr(target, field, value)
    return out


def scenario_controller() -> "_core.ControllerConfig":
    """The shipped gains with :data:`SCENARIO_GAINS` applied (the scenarios' default)."""
    from . import control

    return with_gains(control.ControllerConfig.default(), SCENARIO_GAINS)


#: Beyond the paper (SPEC 8 allows re-taking the snapshot): where the height comes from the
#: snapshot's scale change (3D, take-off), the snapshot is re-taken once the image scale has
#: changed by 6 % since it, half the ~12 % at which the scale registration of this camera and
#: texture loses lock (then the height estimate, and the loop with it, runs away: 3D seeds 2, 3
#: and 8 in W20 = 5 m/s without it). The height estimate becomes the new Z0, so each re-take
#: carries its error on.
RESNAPSHOT_SCALE = 0.06


def _base_config() -> "_core.ClosedLoopConfig":
    c = _core.ClosedLoopConfig()
    c.controller = scenario_controller()
    # Beyond the paper (SPEC section 8 options), on by default here: derotation of flow and
    # snapshot with the IMU attitude, and the accurate (coarse-to-fine) I2A for the snapshot
    # and the frame-to-frame flow. Without derotation f * (attitude change) enters the position
    # and velocity feedback and the loop limit-cycles in pitch and roll (README, "Closed-loop
    # scenarios"). The paper's single-step I2A (D = 32 px) underestimates shifts beyond ~D/2,
    # losing the snapshot past ~10 cm, and overestimates the sub-pixel to few-pixel shifts of
    # hover by 2-2.3x (the finite-difference gradient over +-D, SPEC section 9): the velocity
    # and the loom come out twice too large, which forced gentler gains and a smaller 3D
    # alpha. The accurate flow shares the snapshot's prefilter and pyramid, so it also costs
    # less per frame. set(derotate=False, i2a_mode="paper") gives the paper's configuration.
    c.derotate = True
    c.snapshot = _core.I2AParams.accurate()
    c.flow = _core.I2AParams.accurate()
    # The snapshot registered as a similarity (the image centre's shift with the scale and
    # rotation fitted too, tracked from frame to frame) and checked for a wrong lock (the
    # default ClosedLoopConfig.snapshot_lock). The height swings of 10-25 % in gusts pull a
    # translation-only fit off the centre's displacement by up to 15 px (2D seed 8: 2 cm rms);
    # the similarity fit is within ~2 px, and its registered overlap correlates >= 0.84 in
    # every gust run of seeds 0-9 (the check's threshold is 0.8), where a translation-only
    # overlap, which leaves scale and rotation out, dropped to 0.5-0.8 and was flagged lost.
    c.use_similarity = True
    # IMU-aided flow velocity (control/estimators.hpp, beyond the paper): the accelerometer
    # between frames, the flow's mean velocity pulling it 3 % a frame (time constant ~0.7 s).
    # One frame pair's flow is noisy and filtering it delays it; with it the stiffer position
    # gains hold the snapshot point to ~5 cm in gusts instead of 7-18 cm.
    c.velocity_filter.gain = 0.03
    return c


def _make(name: str, config: "_core.ClosedLoopConfig", seed: int, description: str,
          overrides: Optional[Mapping[str, Any]], kwargs: Mapping[str, Any]) -> Scenario:
    scenario = Scenario(name, config, seed, description)
    scenario.update(overrides, **kwargs)
    return scenario


def snapshot_2d(seed: int = 0, overrides: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> Scenario:
    """Paper section 5: transition from 2 m/s forward flight at 1 m to snapshot hover.

    Optic-flow damping (velocity feedback) from t = 0; one snapshot at t = 3 s, then its
    displacement adds position feedback; 10 s; Dryden W20 = 5 m/s; 2 g / 3 g rotor vibration
    of the camera. Flow and snapshot are scaled by the assumed initial height of 1 m (no
    attitude or loom compensation); height and heading are held from truth sensors."""
    c = _base_config()
    c.duration = 10.0
    c.initial_height = 1.0
    c.initial_velocity_ned = np.array([2.0, 0.0, 0.0])
    c.wind_enabled = True
    c.wind.w20 = 5.0
    c.vibration_enabled = True
    c.horizontal_source = _core.HorizontalSource.vision
    c.height_source = _core.HeightSource.truth
    c.scale_mode = _core.ScaleMode.fixed
    c.assumed_height = 1.0
    c.height_target = 1.0
    c.velocity_feedback_time = 0.0
    c.snapshot_trigger = _core.SnapshotTrigger.time
    c.snapshot_time = 3.0
    c.position_feedback_after_snapshot = True
    return _make("snapshot-2d", c, seed, snapshot_2d.__doc__ or "", overrides, kwargs)


def snapshot_3d(seed: int = 0, overrides: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> Scenario:
    """Paper section 6: 3D snapshot hover at 1 m from rest.

    Snapshot at t = 0.04 s; X and Y as in 2D; height from the snapshot scale change and
    climb rate from frame-to-frame loom blended with the accelerometer (eq 11-15; the paper's
    alpha = beta = 0.1 as in the paper); the initial height Z0 = 1 m sets
    every scale. Dryden W20 = 5 m/s and
    vibration as in 2D."""
    c = _base_config()
    c.duration = 10.0
    c.initial_height = 1.0
    c.wind_enabled = True
    c.wind.w20 = 5.0
    c.vibration_enabled = True
    c.horizontal_source = _core.HorizontalSource.vision
    c.height_source = _core.HeightSource.snapshot
    c.scale_mode = _core.ScaleMode.fixed
    c.assumed_height = 1.0
    c.height_target = 1.0
    # The paper's alpha = beta = 0.1. (With the paper's single-step flow the loom is twice too
    # large and alpha = 0.1 diverged; the accurate flow of _base_config is unbiased.)
    c.height_filter.alpha = 0.1
    c.height_filter.beta = 0.1
    c.velocity_feedback_time = 0.0
    c.snapshot_trigger = _core.SnapshotTrigger.time
    c.snapshot_time = 0.04
    c.resnapshot_scale = RESNAPSHOT_SCALE
    return _make("snapshot-3d", c, seed, snapshot_3d.__doc__ or "", overrides, kwargs)


def bootstrapped_takeoff(seed: int = 0, overrides: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> Scenario:
    """Paper section 7: take-off with the height bootstrapped from loom, then snapshot hover.

    Starts at the known camera height on the ground (0.15 m; the model has no landing gear,
    so the vehicle starts in hover trim there); the height reference climbs at 0.3 m/s to
    1 m; the height is integrated from frame-to-frame loom (h <- h / (1 - L_frame)) and fused
    with the accelerometer; 0.5 s after the climb ends the snapshot is taken and the
    integrated height becomes Z0 of the 3D snapshot filter and the scale of all displacement
    and velocity estimates. Optic-flow damping from t = 0 (scaled by the height estimate),
    position feedback after the snapshot."""
    c = _base_config()
    c.duration = 10.0
    c.initial_height = 0.15
    c.wind_enabled = True
    c.wind.w20 = 5.0
    c.vibration_enabled = True
    c.horizontal_source = _core.HorizontalSource.vision
    c.height_source = _core.HeightSource.bootstrap
    c.scale_mode = _core.ScaleMode.fixed
    c.height_target = 1.0
    c.climb_rate = 0.3
    c.velocity_feedback_time = 0.0
    c.snapshot_trigger = _core.SnapshotTrigger.takeoff_complete
    c.snapshot_delay = 0.5
    c.min_height = 0.02
    c.resnapshot_scale = RESNAPSHOT_SCALE
    # Integrating loom needs it unbiased (the accurate flow of _base_config): the paper's
    # single-step I2A overestimates the small frame-to-frame shifts, which compounds to +50 % in
    # height over the climb.
    return _make("takeoff", c, seed, bootstrapped_takeoff.__doc__ or "", overrides, kwargs)


SCENARIOS: Dict[str, Callable[..., Scenario]] = {
    "snapshot-2d": snapshot_2d,
    "snapshot-3d": snapshot_3d,
    "takeoff": bootstrapped_takeoff,
}


def get(name: str, seed: int = 0, overrides: Optional[Mapping[str, Any]] = None) -> Scenario:
    """The scenario called ``name`` (``snapshot-2d``, ``snapshot-3d`` or ``takeoff``)."""
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}; choose one of {sorted(SCENARIOS)}")
    return SCENARIOS[name](seed=seed, overrides=overrides)

"""The paper's three closed-loop experiments as ready-to-run scenarios.

:func:`snapshot_2d`, :func:`snapshot_3d` and :func:`bootstrapped_takeoff` (by name through
:func:`get` and :data:`SCENARIOS`) each return a :class:`~snaphover.settings.Scenario`: a
name, a seed and a :class:`~snaphover.ClosedLoopConfig` holding every setting of the run
(vehicle, initial condition, wind, vibration, IMU, camera, texture, I2A settings, estimator,
events, gains). What the paper reports of each, and what the simulator holds itself to, is
:ref:`model-scenarios`.

Beyond the paper, on by default in all three (``set(derotate=False, i2a_mode="paper")`` gives
the paper's configuration): the flow and the snapshot are derotated with the IMU attitude,
both use the accurate (coarse-to-fine) I2A, the snapshot is registered as a similarity
(shift, scale and rotation) with a lock check, the flow velocity is IMU-aided, and where the
height comes from the snapshot's scale change the snapshot is re-taken once the scale has
changed by :data:`RESNAPSHOT_SCALE`. The gains are the shipped ITAE gains with
:data:`SCENARIO_GAINS` on top.

Override any setting by keyword, by dotted key, or on the config directly; the keys and
shortcuts are those of :mod:`snaphover.settings`.

Examples
--------
>>> import snaphover as sh
>>> s = sh.scenarios.snapshot_2d(seed=1, duration=1.0, w20=3.0)
>>> s.set("controller.x.kp", 0.5).set("snapshot.patch", 96)
Scenario('snapshot-2d', seed=1, duration=1.0 s, frames=50)
>>> s.config.camera_width = 200
>>> result = s.run()
>>> result.status, result.config["camera_width"]
('ok', 200)
"""
from __future__ import annotations

import inspect
from typing import Any, Callable, Dict, Mapping, Optional

import numpy as np

from . import _core
from .settings import Scenario, _parse_value, result_from_loop  # noqa: F401  (the public names live here too)

__all__ = ["Scenario", "snapshot_2d", "snapshot_3d", "bootstrapped_takeoff", "SCENARIOS", "get", "SCENARIO_GAINS",
           "RESNAPSHOT_SCALE", "scenario_controller", "with_gains"]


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


#: The scenario gains (``data/scenario_gains.json``): ``{dotted controller key: value}``, as
#: :func:`with_gains` applies them.
SCENARIO_GAINS: Dict[str, Any] = _load_scenario_gains()


def with_gains(config: "_core.ControllerConfig", gains: Mapping[str, Any]) -> "_core.ControllerConfig":
    """A copy of a controller configuration with gains applied.

    Parameters
    ----------
    config : ControllerConfig
        The configuration; not changed.
    gains : mapping of str to object
        Dotted keys into its PIDs and sections (``"yaw.kp"``, ``"gust.yaw_lead"``) or its own
        fields (``"rotor_command_lag"``), and their values.

    Returns
    -------
    ControllerConfig
        The copy.

    Raises
    ------
    ValueError
        If a key names no setting of the configuration.
    """
    out = config.copy()
    for key, value in gains.items():
        *path, field = key.split(".")
        target = getattr(out, path[0], None) if len(path) == 1 else (out if not path else None)
        if target is None or not hasattr(target, field) or callable(getattr(target, field)):
            raise ValueError(f"unknown controller setting {key!r}")
        setattr(target, field, value)
    return out


def scenario_controller() -> "_core.ControllerConfig":
    """The scenarios' controller: the shipped gains with :data:`SCENARIO_GAINS` applied.

    Returns
    -------
    ControllerConfig
        A new configuration (:ref:`model-control`, :ref:`model-itae`).
    """
    from . import control

    return with_gains(control.ControllerConfig.default(), SCENARIO_GAINS)


#: Beyond the paper (an option :ref:`model-scenarios` allows: re-taking the snapshot): where
#: the height comes from the snapshot's scale change (3D, take-off), the snapshot is re-taken
#: once the image scale has changed by 6 % since it, half the ~12 % at which the scale
#: registration of this camera and texture loses lock (then the height estimate, and the loop
#: with it, runs away: 3D seeds 2, 3 and 8 in W20 = 5 m/s without it). The height estimate
#: becomes the new Z0, so each re-take carries its error on.
RESNAPSHOT_SCALE = 0.06


def _base_config() -> "_core.ClosedLoopConfig":
    c = _core.ClosedLoopConfig()
    c.controller = scenario_controller()
    # Beyond the paper (its options: docs/model.md § The scenarios and what the paper reports),
    # on by default here: derotation of flow and snapshot with the IMU attitude, and the
    # accurate (coarse-to-fine) I2A for the snapshot and the frame-to-frame flow. Without
    # derotation f * (attitude change) enters the position and velocity feedback and the loop
    # limit-cycles in pitch and roll (README, "Closed-loop scenarios"). The paper's single-step
    # I2A (D = 32 px) underestimates shifts beyond ~D/2, losing the snapshot past ~10 cm, and
    # overestimates the sub-pixel to few-pixel shifts of hover by 2-2.3x (the finite-difference
    # gradient over +-D: docs/model.md § I2A: the paper's single step and coarse-to-fine): the
    # velocity and the loom come out twice too large, which forced gentler gains and a smaller
    # 3D alpha. The accurate flow shares the snapshot's prefilter and pyramid, so it also costs
    # less per frame. set(derotate=False, i2a_mode="paper") gives the paper's configuration.
    c.derotate = True
    c.snapshot = _core.I2AParams.accurate()
    c.flow = _core.I2AParams.accurate()
    # Where a vision height needs loom (3D, take-off), the frame-to-frame flow field is computed
    # at a pyramid level (auto: level 2 for the 400 px camera; similarity fitted at level 3, the
    # per-patch residual at level 2) instead of full resolution: ~1/12 of the cost, the same
    # patch geometry and so the same mean-flow response to attitude changes (its velocity is
    # what the 3D height acceptance hangs on: see ClosedLoopConfig.flow_similarity), a loom as
    # unbiased with ~1.3x the noise. Over seeds 0-19 in W20 = 5 m/s gusts: 3D height rms worst
    # 1.84 cm (full field 1.71), take-off height at the snapshot worst 9.2 % (full field 9.3 %).
    # set(flow_field_level=0): the full field.
    c.flow_field_level = -1  # auto (ClosedLoopConfig::kAutoFlowFieldLevel)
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


def _summary(factory: Callable[..., Scenario]) -> str:
    """A factory's description: its docstring up to the Parameters section."""
    return inspect.cleandoc(factory.__doc__ or "").split("\n\nParameters\n", 1)[0]


def _make(name: str, config: "_core.ClosedLoopConfig", seed: int, description: str,
          overrides: Optional[Mapping[str, Any]], kwargs: Mapping[str, Any]) -> Scenario:
    scenario = Scenario(name, config, seed, description)
    scenario.update(overrides, **kwargs)
    return scenario


def snapshot_2d(seed: int = 0, overrides: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> Scenario:
    """Paper section 5: transition from 2 m/s forward flight at 1 m to snapshot hover.

    Optic-flow damping (velocity feedback) from t = 0; one snapshot at t = 3 s, then its
    displacement adds position feedback; 10 s; Dryden W20 = 5 m/s; 2 g / 3 g rotor vibration
    of the camera (:ref:`model-dryden`, :ref:`model-vibration`). Flow and snapshot are
    scaled by the assumed initial height of 1 m; height and heading are held from truth
    sensors. What the paper reports and the simulator must reproduce:
    :ref:`model-scenarios`, :ref:`model-acceptance`.

    Parameters
    ----------
    seed : int, optional
        The run's seed, in [0, 2**64): the gusts', and through
        :func:`~snaphover.settings.derived_seed` the IMU's. Default 0.
    overrides : mapping of str to object, optional
        Settings by dotted key (:meth:`~snaphover.settings.Scenario.set`), applied before
        ``kwargs``.
    **kwargs
        More settings by keyword (``duration=5.0``, ``w20=3.0``, ``wind__convection="airspeed"``).

    Returns
    -------
    Scenario
        The scenario ``"snapshot-2d"``, ready to :meth:`~snaphover.settings.Scenario.run` or
        :meth:`~snaphover.settings.Scenario.build`.

    Raises
    ------
    ValueError
        If a setting's key is unknown or its value of the wrong type
        (:meth:`~snaphover.settings.Scenario.set`), or the seed is not in [0, 2**64).

    Examples
    --------
    The paper's first claim, the speed from 2 m/s to below 1 m/s within 1 s:

    >>> import snaphover as sh
    >>> result = sh.scenarios.snapshot_2d(seed=1, duration=2.0).run()
    >>> summary = result.summary()
    >>> summary["initial_speed"], summary["speed_at_1s"] < 1.0
    (2.0, True)
    """
    c = _base_config()
    c.duration = 10.0
    c.initial_height = _core.HOVER_HEIGHT
    c.initial_velocity_ned = np.array([2.0, 0.0, 0.0])
    c.wind_enabled = True
    c.wind.w20 = 5.0
    c.vibration_enabled = True
    c.horizontal_source = _core.HorizontalSource.vision
    c.height_source = _core.HeightSource.truth
    c.scale_mode = _core.ScaleMode.fixed
    c.assumed_height = _core.HOVER_HEIGHT
    c.height_target = _core.HOVER_HEIGHT
    c.velocity_feedback_time = 0.0
    c.snapshot_trigger = _core.SnapshotTrigger.time
    c.snapshot_time = 3.0
    c.position_feedback_after_snapshot = True
    return _make("snapshot-2d", c, seed, _summary(snapshot_2d), overrides, kwargs)


def snapshot_3d(seed: int = 0, overrides: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> Scenario:
    """Paper section 6: 3D snapshot hover at 1 m from rest.

    Snapshot at t = 0.04 s; X and Y as in 2D; height from the snapshot's scale change and
    climb rate from frame-to-frame loom, blended with the accelerometer (the paper's eq 11-15
    with its alpha = beta = 0.1: :ref:`model-loom`); the initial height Z0 = 1 m sets every
    scale. Dryden W20 = 5 m/s and vibration as in 2D. :ref:`model-scenarios`.

    Parameters
    ----------
    seed : int, optional
        The run's seed, in [0, 2**64): the gusts', and through
        :func:`~snaphover.settings.derived_seed` the IMU's. Default 0.
    overrides : mapping of str to object, optional
        Settings by dotted key (:meth:`~snaphover.settings.Scenario.set`), applied before
        ``kwargs``.
    **kwargs
        More settings by keyword (``duration=5.0``, ``w20=3.0``, ``wind__convection="airspeed"``).

    Returns
    -------
    Scenario
        The scenario ``"snapshot-3d"``, ready to :meth:`~snaphover.settings.Scenario.run` or
        :meth:`~snaphover.settings.Scenario.build`.

    Raises
    ------
    ValueError
        If a setting's key is unknown or its value of the wrong type
        (:meth:`~snaphover.settings.Scenario.set`), or the seed is not in [0, 2**64).

    Examples
    --------
    >>> import snaphover as sh
    >>> result = sh.scenarios.snapshot_3d(seed=1, duration=1.0).run()
    >>> result.snapshot_time
    0.04
    >>> result.summary()["height_estimate_rms_error"] < 0.02   # m
    True
    """
    c = _base_config()
    c.duration = 10.0
    c.initial_height = _core.HOVER_HEIGHT
    c.wind_enabled = True
    c.wind.w20 = 5.0
    c.vibration_enabled = True
    c.horizontal_source = _core.HorizontalSource.vision
    c.height_source = _core.HeightSource.snapshot
    c.scale_mode = _core.ScaleMode.fixed
    c.assumed_height = _core.HOVER_HEIGHT
    c.height_target = _core.HOVER_HEIGHT
    # The paper's alpha = beta = 0.1. (With the paper's single-step flow the loom is twice too
    # large and alpha = 0.1 diverged; the accurate flow of _base_config is unbiased.)
    c.height_filter.alpha = 0.1
    c.height_filter.beta = 0.1
    c.velocity_feedback_time = 0.0
    c.snapshot_trigger = _core.SnapshotTrigger.time
    c.snapshot_time = 0.04
    c.resnapshot_scale = RESNAPSHOT_SCALE
    return _make("snapshot-3d", c, seed, _summary(snapshot_3d), overrides, kwargs)


def bootstrapped_takeoff(seed: int = 0, overrides: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> Scenario:
    """Paper section 7: take-off with the height bootstrapped from loom, then snapshot hover.

    Starts at the known camera height on the ground (0.15 m; the model has no landing gear,
    so the vehicle starts in hover trim there); the height reference climbs at 0.3 m/s to
    1 m; the height is integrated from frame-to-frame loom (h <- h / (1 - L_frame)) and fused
    with the accelerometer; 0.5 s after the climb ends the snapshot is taken and the
    integrated height becomes Z0 of the 3D snapshot filter and the scale of all displacement
    and velocity estimates. Optic-flow damping from t = 0 (scaled by the height estimate),
    position feedback after the snapshot. :ref:`model-loom`, :ref:`model-scenarios`.

    Parameters
    ----------
    seed : int, optional
        The run's seed, in [0, 2**64): the gusts', and through
        :func:`~snaphover.settings.derived_seed` the IMU's. Default 0.
    overrides : mapping of str to object, optional
        Settings by dotted key (:meth:`~snaphover.settings.Scenario.set`), applied before
        ``kwargs``.
    **kwargs
        More settings by keyword (``duration=5.0``, ``w20=3.0``, ``wind__convection="airspeed"``).

    Returns
    -------
    Scenario
        The scenario ``"takeoff"``, ready to :meth:`~snaphover.settings.Scenario.run` or
        :meth:`~snaphover.settings.Scenario.build`.

    Raises
    ------
    ValueError
        If a setting's key is unknown or its value of the wrong type
        (:meth:`~snaphover.settings.Scenario.set`), or the seed is not in [0, 2**64).

    Examples
    --------
    >>> import snaphover as sh
    >>> result = sh.scenarios.bootstrapped_takeoff(seed=1, duration=2.0).run()
    >>> round(float(result.height[0]), 2), bool(result.height[-1] > 0.5)   # m: climbing
    (0.15, True)
    """
    c = _base_config()
    c.duration = 10.0
    c.initial_height = 0.15
    c.wind_enabled = True
    c.wind.w20 = 5.0
    c.vibration_enabled = True
    c.horizontal_source = _core.HorizontalSource.vision
    c.height_source = _core.HeightSource.bootstrap
    c.scale_mode = _core.ScaleMode.fixed
    c.height_target = _core.HOVER_HEIGHT
    c.climb_rate = 0.3
    c.velocity_feedback_time = 0.0
    c.snapshot_trigger = _core.SnapshotTrigger.takeoff_complete
    c.snapshot_delay = 0.5
    c.min_height = 0.02
    c.resnapshot_scale = RESNAPSHOT_SCALE
    # Integrating loom needs it unbiased (the accurate flow of _base_config): the paper's
    # single-step I2A overestimates the small frame-to-frame shifts, which compounds to +50 % in
    # height over the climb.
    return _make("takeoff", c, seed, _summary(bootstrapped_takeoff), overrides, kwargs)


#: The library by name: ``{"snapshot-2d": snapshot_2d, "snapshot-3d": snapshot_3d,
#: "takeoff": bootstrapped_takeoff}``; each factory takes ``seed=`` and ``overrides=``.
SCENARIOS: Dict[str, Callable[..., Scenario]] = {
    "snapshot-2d": snapshot_2d,
    "snapshot-3d": snapshot_3d,
    "takeoff": bootstrapped_takeoff,
}


def get(name: str, seed: int = 0, overrides: Optional[Mapping[str, Any]] = None) -> Scenario:
    """The library's scenario of a name.

    Parameters
    ----------
    name : str
        ``"snapshot-2d"``, ``"snapshot-3d"`` or ``"takeoff"`` (the keys of :data:`SCENARIOS`).
    seed : int, optional
        The run's seed, in [0, 2**64). Default 0.
    overrides : mapping of str to object, optional
        Settings by dotted key (:meth:`~snaphover.settings.Scenario.set`).

    Returns
    -------
    Scenario
        A new scenario.

    Raises
    ------
    ValueError
        If ``name`` is not in :data:`SCENARIOS`, or a setting or the seed is wrong.

    Examples
    --------
    >>> import snaphover as sh
    >>> sh.scenarios.get("takeoff", seed=2, overrides={"duration": 1.0})
    Scenario('takeoff', seed=2, duration=1.0 s, frames=50)
    """
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}; choose one of {sorted(SCENARIOS)}")
    return SCENARIOS[name](seed=seed, overrides=overrides)

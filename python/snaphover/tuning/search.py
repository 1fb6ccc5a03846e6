"""The search: Nelder-Mead over the log-gains within box bounds, and its result."""
from __future__ import annotations

import dataclasses
import math
import time
import warnings
from typing import Dict, Mapping, Optional, Sequence, Tuple, Union, cast

import numpy as np
import scipy.optimize

from .._core import HelicopterParams  # the C++ type (the model module is imported where used)
from ..control import ControllerConfig, PidGains
from .channels import BOUND_REASONS, DEFAULT_BOUNDS, INITIAL_GAINS, _check_channel, gain_names, pid_names
from .loop import GainVector, LoopSpec, _LoopMatrices, _poles, _simulate, loop_spec
from .objectives import NONLINEAR_STEP, UNSTABLE_COST, damping_ratios, itae, itae_cost, nonlinear_step_response

#: What tune_itae's x0 may be: None, gains by name, or the numbers in gain_names order.
_StartGains = Union[None, Mapping[str, float], Sequence[float], np.ndarray]


@dataclasses.dataclass
class TuningResult:
    """Outcome of :func:`~snaphover.tuning.search.tune_itae`: the tuned gains, their ITAE and
    closed-loop poles, and the search's record (:ref:`model-itae`)."""

    channel: str
    gains: Dict[str, PidGains]  #: tuned PIDs by ControllerConfig name (e.g. {"roll": ..., "y": ...})
    itae: float  #: ITAE of the tuned loop (s^2, unit step, finite horizon)
    initial_itae: float  #: ITAE of the starting gains
    initial_gains: Dict[str, PidGains]
    closed_loop_poles: np.ndarray  #: exact continuous equivalents ln(z)/T of the lifted loop, slowest first
    initial_poles: np.ndarray
    min_damping: float
    spec: LoopSpec
    nit: int
    nfev: int
    elapsed: float  #: seconds of wall time
    success: bool
    message: str
    evaluate: str = "linear"  #: "linear" or "nonlinear": what .itae and .step_response() use
    step: float = 1.0  #: step size of the evaluation (1 for the linear one)
    base: Optional[ControllerConfig] = None

    @property
    def gain_vector(self) -> np.ndarray:
        """The tuned gains in :func:`~snaphover.tuning.channels.gain_names` order."""
        return _vector(self.channel, self.gains)

    @property
    def damping(self) -> float:
        """Smallest damping ratio among the closed-loop poles."""
        return float(damping_ratios(self.closed_loop_poles).min())

    @property
    def stable(self) -> bool:
        """Whether every closed-loop pole has a negative real part."""
        return bool(np.all(self.closed_loop_poles.real < 0))

    def step_response(self, initial: bool = False) -> Tuple[np.ndarray, np.ndarray]:
        """The reference-step response of the tuned (or the initial) loop.

        Parameters
        ----------
        initial : bool, default False
            The starting gains' response instead.

        Returns
        -------
        tuple of numpy.ndarray
            ``(t, y)``: times (s) at the dynamics rate over the tuning horizon and the tracked
            output (1 = the step), on the linear loop or, with ``evaluate="nonlinear"``, the
            nonlinear helicopter.
        """
        gains = self.gain_vector if not initial else _vector(self.channel, self.initial_gains)
        if self.evaluate == "nonlinear":
            config = _apply(self.channel, gains, cast(ControllerConfig, self.base))  # tune_itae sets base
            t, y, _ = nonlinear_step_response(self.channel, config, self.step, self.spec.horizon, self.spec.outer_period)
            return t, y
        spec = dataclasses.replace(self.spec, objective="reference")
        t, y, _ = _simulate(spec, _LoopMatrices(spec), gains)
        return t, y

    @property
    def objective(self) -> str:
        """What :attr:`itae` scores: ``"reference"`` (a unit step of the reference) or
        ``"disturbance"``."""
        return self.spec.objective

    def disturbance_response(self, initial: bool = False) -> Tuple[np.ndarray, np.ndarray]:
        """The disturbance response of the tuned (or the initial) loop; height and yaw only.

        Parameters
        ----------
        initial : bool, default False
            The starting gains' response instead.

        Returns
        -------
        tuple of numpy.ndarray
            ``(t, y)``: times (s) and the deviation of the tracked output (rad or m) after a
            unit step of its acceleration (1 rad/s^2 of yaw, 1 m/s^2 of climb;
            :data:`~snaphover.tuning.loop.DISTURBANCE`), on the linear loop.
        """
        gains = self.gain_vector if not initial else _vector(self.channel, self.initial_gains)
        spec = dataclasses.replace(self.spec, objective="disturbance")
        t, y, _ = _simulate(spec, _LoopMatrices(spec), gains)
        return t, y

    def settling_time(self, band: float = 0.02, initial: bool = False) -> float:
        """The time after which the step response stays within ``band`` of 1.

        Parameters
        ----------
        band : float, default 0.02
            Half-width of the band, a fraction of the step.
        initial : bool, default False
            Of the starting gains instead.

        Returns
        -------
        float
            s; inf if it never settles within the horizon.
        """
        t, y = self.step_response(initial=initial)
        outside = np.nonzero(np.abs(y - 1.0) > band)[0]
        if outside.size == 0:
            return 0.0
        last = outside[-1]
        return math.inf if last + 1 >= t.size else float(t[last + 1])

    def apply(self, config: Optional[ControllerConfig] = None) -> ControllerConfig:
        """A copy of ``config`` with this channel's tuned gains.

        Parameters
        ----------
        config : snaphover.ControllerConfig, optional
            Default: the shipped one.

        Returns
        -------
        snaphover.ControllerConfig
        """
        out = (ControllerConfig.default() if config is None else config).copy()
        for name, g in self.gains.items():
            setattr(out, name, g)
        return out


def _vector(channel: str, gains: Dict[str, PidGains]) -> np.ndarray:
    return np.array([v for name in pid_names(channel) for v in (gains[name].kp, gains[name].ki, gains[name].kd)])


def _pid_dict(channel: str, vector: GainVector, base: ControllerConfig) -> Dict[str, PidGains]:
    out = {}
    for i, name in enumerate(pid_names(channel)):
        g = getattr(base.copy(), name)
        g.kp, g.ki, g.kd = (float(v) for v in vector[3 * i : 3 * i + 3])
        out[name] = g
    return out


def _apply(channel: str, vector: GainVector, base: ControllerConfig) -> ControllerConfig:
    out = base.copy()
    for name, g in _pid_dict(channel, vector, base).items():
        setattr(out, name, g)
    return out


def _parse_x0(channel: str, x0: _StartGains) -> np.ndarray:
    names = gain_names(channel)
    if x0 is None:
        x0 = INITIAL_GAINS[channel]
    if isinstance(x0, dict):
        unknown = set(x0) - set(names)
        if unknown:
            raise ValueError(f"x0: unknown gain name(s) {sorted(unknown)}; expected {names}")
        merged = dict(INITIAL_GAINS[channel])
        merged.update(x0)
        x0 = [merged[k] for k in names]
    vec = np.asarray(x0, dtype=float)
    if vec.shape != (len(names),):
        raise ValueError(f"x0 must hold {len(names)} gains {names}, got shape {vec.shape}")
    for name, value in zip(names, vec):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"x0.{name} must be positive and finite (the search is over log-gains), got {value}")
    return vec


def tune_itae(
    channel: str = "lateral",
    x0: _StartGains = None,
    *,
    maxiter: int = 1500,
    xatol: float = 1e-3,
    fatol: float = 1e-6,
    step: float = 0.3,
    min_damping: float = 0.3,
    bounds: Optional[Dict[str, Tuple[float, float]]] = None,
    horizon: float = 10.0,
    servo_tau: Optional[float] = None,
    delay: Optional[float] = None,
    dt: Optional[float] = None,
    outer_period: Optional[float] = None,
    outer_latency: int = 0,
    source: str = "model",
    base: Optional[ControllerConfig] = None,
    progress: bool = True,
    evaluate: str = "linear",
    step_size: Optional[float] = None,
    objective: str = "reference",
    params: Optional[HelicopterParams] = None,
) -> TuningResult:
    """Tune one channel's PIDs for minimum ITAE with Nelder-Mead (:ref:`model-itae`).

    The cascades tune the inner attitude and outer position PIDs (six gains), the height and
    yaw channels their single PID (three). The search is over the log-gains within box bounds
    and is deterministic (Nelder-Mead, fixed initial simplex).

    Parameters
    ----------
    channel : {"lateral", "longitudinal", "height", "yaw"}, default "lateral"
        ``"lateral"`` (roll + y PIDs), ``"longitudinal"`` (pitch + x PIDs), ``"height"`` or
        ``"yaw"``.
    x0 : dict or sequence of float, optional
        Starting gains: None (:data:`~snaphover.tuning.channels.INITIAL_GAINS`), a dict by
        GAIN_ORDER name (missing ones from INITIAL_GAINS) or the numbers ``(inner kp, ki, kd,
        outer kp, ki, kd)`` (three for a single channel); positive and finite.
    maxiter : int, default 1500
        Nelder-Mead iterations, > 0.
    xatol, fatol : float, default 1e-3, 1e-6
        Nelder-Mead tolerances (xatol in log-gain units).
    step : float, default 0.3
        Initial simplex size in log-gain units, > 0 (0.3 = a factor 1.35 per gain).
    min_damping : float, default 0.3
        Soft floor on the closed-loop damping ratio, [0, 1) (0: pure ITAE); see the package
        doc.
    bounds : dict, optional
        Per-gain (low, high), 0 < low < high < inf, by GAIN_ORDER name, merged over
        :data:`~snaphover.tuning.channels.DEFAULT_BOUNDS`; ``x0`` must lie inside them.
    horizon : float, default 10
        ITAE horizon, s (at least two outer periods).
    servo_tau, delay : float, optional
        Servo lag and transport delay, s (default: the vehicle's, ``HelicopterParams``).
    dt, outer_period : float, optional
        Dynamics step and outer (camera) period, s (default: the closed loop's,
        ``ClosedLoopConfig``); the period a whole number of steps.
    outer_latency : int, default 0
        Age of the outer loop's position and velocity measurements, 0 to 10 outer periods (0:
        the current state, as with truth feedback; 1: one camera frame, as when the image of
        frame k is processed and used at frame k + 1). Cascaded channels only.
    source : {"model", "paper", "auto"}, default "model"
        The linear model, see :func:`~snaphover.tuning.plants.channel_model`.
    base : snaphover.ControllerConfig, optional
        Configuration providing the derivative filters and the non-tuned fields of the
        returned gains (default: the shipped configuration).
    progress : bool, default True
        Show a tqdm bar.
    evaluate : {"linear", "nonlinear"}, default "linear"
        ``"linear"`` (a few ms per candidate) or ``"nonlinear"``: each candidate that the
        linear loop finds stable is flown on the nonlinear helicopter (truth feedback, delay,
        servo lags and limits, :func:`snaphover.control.fly_truth`; ~20 ms per candidate)
        for a step of ``step_size`` (default
        :data:`~snaphover.tuning.objectives.NONLINEAR_STEP`), and the ITAE of its normalised
        response is the cost; a run that diverges costs ``1e3 + 1e3 * (fraction of the
        horizon not flown)``. The poles stay the linear ones.
    step_size : float, optional
        The nonlinear evaluation's step, m or rad.
    objective : {"reference", "disturbance"}, default "reference"
        ``"reference"``: ITAE of a unit reference step; ``"disturbance"`` (height and yaw):
        ITAE of the deviation after a unit step of the output's acceleration entering at the
        plant, i.e. disturbance rejection (scaled as
        :data:`~snaphover.tuning.loop.DISTURBANCE` says); ``step_response()`` stays the
        reference step, ``disturbance_response()`` gives this one.
    params : snaphover.HelicopterParams, optional
        The vehicle to tune for (default: the default vehicle): its own linearisation about
        its hover trim, servo lag and delay (linear evaluation only).

    Returns
    -------
    TuningResult

    Raises
    ------
    ValueError
        For a bad setting, naming it, or a combination the evaluation does not model.

    Examples
    --------
    >>> from snaphover import tuning
    >>> result = tuning.tune_itae("yaw", maxiter=40, progress=False)
    >>> result.stable, sorted(result.gains)
    (True, ['yaw'])
    >>> result.itae <= result.initial_itae
    True
    """
    _check_channel(channel)
    start = _parse_x0(channel, x0)
    if not (isinstance(maxiter, int) and maxiter > 0):
        raise ValueError(f"maxiter must be a positive int, got {maxiter!r}")
    if not (math.isfinite(step) and step > 0):
        raise ValueError(f"step must be positive and finite, got {step!r}")
    if not (isinstance(min_damping, (int, float)) and 0.0 <= min_damping < 1.0):
        raise ValueError(f"min_damping must be in [0, 1), got {min_damping!r}")
    names = gain_names(channel)
    box = dict(DEFAULT_BOUNDS[channel])
    if bounds is not None:
        unknown = set(bounds) - set(names)
        if unknown:
            raise ValueError(f"bounds: unknown gain name(s) {sorted(unknown)}; expected {names}")
        box.update(bounds)
    for name, value in zip(names, start):
        low, high = box[name]
        if not (0.0 < low < high and math.isfinite(high)):
            raise ValueError(f"bounds.{name} must satisfy 0 < low < high < inf, got {box[name]}")
        if not (low <= value <= high):
            raise ValueError(f"x0.{name} = {value} lies outside bounds.{name} = {box[name]}")
    log_bounds = [(math.log(box[n][0]), math.log(box[n][1])) for n in names]
    base = ControllerConfig.default() if base is None else base
    spec = loop_spec(channel, source=source, servo_tau=servo_tau, delay=delay, dt=dt,
                     outer_period=outer_period, horizon=horizon, base=base, outer_latency=outer_latency,
                     objective=objective, params=params)
    mats = _LoopMatrices(spec)
    t0 = time.perf_counter()
    if evaluate not in ("linear", "nonlinear"):
        raise ValueError(f"evaluate must be 'linear' or 'nonlinear', got {evaluate!r}")
    if evaluate == "nonlinear" and params is not None:
        raise ValueError("params is modelled by the linear evaluation only (the nonlinear step flies the default vehicle)")
    if evaluate == "nonlinear" and spec.disturbance:
        raise ValueError("objective='disturbance' is evaluated on the linear loop only")
    if evaluate == "nonlinear" and outer_latency:
        raise ValueError("outer_latency is modelled by the linear evaluation only (the truth loop has none)")
    if evaluate == "nonlinear":
        step_size = NONLINEAR_STEP[channel] if step_size is None else step_size
        if not (isinstance(step_size, (int, float)) and math.isfinite(step_size) and step_size > 0):
            raise ValueError(f"step_size must be positive and finite, got {step_size!r}")
    elif step_size is not None:
        raise ValueError("step_size applies to evaluate='nonlinear' only")

    def evaluate_gains(gains: np.ndarray) -> Tuple[float, float]:
        """(cost, itae) of one candidate."""
        cost_value, itae_value, worst = itae_cost(spec, gains, min_damping, mats)
        if evaluate == "linear" or not math.isfinite(itae_value):
            return cost_value, itae_value
        penalty = cost_value - itae_value  # the damping penalty of the linear loop
        # (step_size was set above for evaluate="nonlinear", the only case that gets here)
        t, y, finite = nonlinear_step_response(channel, _apply(channel, gains, base), float(cast(float, step_size)),
                                               spec.horizon, spec.outer_period)
        if not finite:
            flown = len(t) / int(round(spec.horizon / spec.dt))
            return UNSTABLE_COST + UNSTABLE_COST * (1.0 - flown), math.inf
        value = itae(t, y)
        return value + penalty, value

    _, initial_itae = evaluate_gains(start)

    def cost(logk: np.ndarray) -> float:
        return evaluate_gains(np.exp(logk))[0]

    # Fixed initial simplex: each gain scaled by e^step (or e^-step where that leaves the box).
    origin = np.log(start)
    vertices = [origin]
    for i in range(len(names)):
        v = origin.copy()
        v[i] += step if origin[i] + step <= log_bounds[i][1] else -step
        vertices.append(v)
    simplex = np.vstack(vertices)
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=maxiter, desc=f"ITAE {channel}", unit="it", leave=False)
    def callback(intermediate_result: scipy.optimize.OptimizeResult) -> None:
        if bar is not None:
            bar.update(1)
            bar.set_postfix(cost=f"{intermediate_result.fun:.4g}")

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            res = scipy.optimize.minimize(
                cost, np.log(start), method="Nelder-Mead", callback=callback, bounds=log_bounds,
                options={"maxiter": maxiter, "xatol": xatol, "fatol": fatol, "initial_simplex": simplex},
            )
    finally:
        if bar is not None:
            bar.close()
    tuned = np.exp(res.x)
    _, value = evaluate_gains(tuned)
    poles, _ = _poles(mats.lifted(tuned)[0], spec.outer_period)
    initial_poles, _ = _poles(mats.lifted(start)[0], spec.outer_period)
    return TuningResult(
        channel=channel,
        gains=_pid_dict(channel, tuned, base),
        itae=value,
        initial_itae=initial_itae,
        initial_gains=_pid_dict(channel, start, base),
        closed_loop_poles=poles,
        initial_poles=initial_poles,
        min_damping=float(min_damping),
        evaluate=evaluate,
        step=1.0 if evaluate == "linear" else float(cast(float, step_size)),  # set for "nonlinear"
        base=base,
        spec=spec,
        nit=int(res.nit),
        nfev=int(res.nfev),
        elapsed=time.perf_counter() - t0,
        success=bool(res.success),
        message=str(res.message),
    )


def bounds_that_bind(result: TuningResult, rtol: float = 1e-6) -> Dict[str, str]:
    """The gains of a tuning result that sit on a default bound, with the reason that bound binds.

    Parameters
    ----------
    result : TuningResult
    rtol : float, default 1e-6
        Relative tolerance of "on the bound".

    Returns
    -------
    dict
        ``{gain name: "lower bound 0.05: <reason>"}`` from
        :data:`~snaphover.tuning.channels.BOUND_REASONS`; "no reason recorded" means the bound
        should be widened.
    """
    bounds = DEFAULT_BOUNDS[result.channel]
    out: Dict[str, str] = {}
    for name, value in zip(gain_names(result.channel), result.gain_vector):
        low, high = bounds[name]
        if math.isclose(value, low, rel_tol=rtol) or math.isclose(value, high, rel_tol=rtol):
            side = "lower" if math.isclose(value, low, rel_tol=rtol) else "upper"
            reason = BOUND_REASONS.get(f"{result.channel}.{name}", BOUND_REASONS.get(name, "no reason recorded"))
            out[name] = f"{side} bound {low if side == 'lower' else high:g}: {reason}"
    return out

"""What a candidate's gains cost: the ITAE of the lifted loop's step (or disturbance) response,
a damping floor, and the nonlinear helicopter's step response for evaluate="nonlinear"."""
from __future__ import annotations

import math
from typing import Optional, Tuple

import numpy as np

from ..control import ControllerConfig
from .loop import DISTURBANCE, GainVector, LoopSpec, _LoopMatrices, _poles, _simulate, _vehicle_defaults

#: the weight of the damping floor's shortfall (see the package doc)
DAMPING_PENALTY = 10.0
#: the cost of an unstable candidate, plus this much per 1/s of its largest Re s
UNSTABLE_COST = 1e3

def itae(t: np.ndarray, y: np.ndarray, target: float = 1.0) -> float:
    """The integral of time times absolute error, by the rectangle rule.

    Parameters
    ----------
    t : numpy.ndarray
        Uniform times, s, from t[0] = 0.
    y : numpy.ndarray
        The response at ``t``.
    target : float, default 1
        The error is ``target - y`` (0 for a disturbance response).

    Returns
    -------
    float
        s^2 times the unit of ``y``.

    Examples
    --------
    >>> import numpy as np
    >>> from snaphover.tuning import itae
    >>> t = np.arange(0.0, 10.0, 0.001)
    >>> round(itae(t, 1.0 - np.exp(-t)), 3)    # a first-order lag of 1 s: ITAE = 1 s^2
    1.0
    """
    dt = t[1] - t[0]
    return float(np.sum(t * np.abs(target - y)) * dt)


def damping_ratios(poles: np.ndarray) -> np.ndarray:
    """The damping ratio ``-Re s / abs(s)`` of each pole.

    Parameters
    ----------
    poles : numpy.ndarray
        Complex poles, 1/s.

    Returns
    -------
    numpy.ndarray
        One ratio per pole (1 for a real stable pole, < 0 for an unstable one).
    """
    ratios: np.ndarray = -poles.real / np.maximum(np.abs(poles), 1e-300)
    return ratios


def itae_cost(
    spec: LoopSpec, gains: GainVector, min_damping: float = 0.0, _mats: Optional[_LoopMatrices] = None
) -> Tuple[float, float, float]:
    """What one gain vector costs the search.

    Parameters
    ----------
    spec : snaphover.tuning.LoopSpec
        The channel's loop.
    gains : array_like
        The gains in GAIN_ORDER (six, or three for a single channel).
    min_damping : float, default 0
        The damping floor, [0, 1).

    Returns
    -------
    tuple of float
        ``(cost, itae, max Re s)``. Unstable: cost ``1e3 + 1e3 * max Re s`` and itae inf;
        stable: the ITAE plus the damping penalty.
    """
    mats = _mats or _LoopMatrices(spec)
    phi, _, _, _ = mats.lifted(gains)
    s, _ = _poles(phi, spec.outer_period)
    worst = float(s.real.max())
    if worst >= 0.0:
        return UNSTABLE_COST + UNSTABLE_COST * worst, math.inf, worst
    t, y, _ = _simulate(spec, mats, gains)
    value = itae(t, y, 0.0 if spec.disturbance else 1.0) * (DISTURBANCE[spec.channel][1] if spec.disturbance else 1.0)
    if not math.isfinite(value):
        return UNSTABLE_COST, math.inf, worst
    zeta = float(damping_ratios(s).min())
    return value + DAMPING_PENALTY * max(0.0, min_damping - zeta), value, worst


#: default step of the nonlinear evaluation per channel (m, m, m, rad): small enough to stay
#: near the linear regime and inside the tilt and authority limits.
NONLINEAR_STEP = {"lateral": 0.1, "longitudinal": 0.1, "height": 0.1, "yaw": 0.1}


def nonlinear_step_response(
    channel: str, config: ControllerConfig, step: float, horizon: float, outer_period: Optional[float] = None
) -> Tuple[np.ndarray, np.ndarray, bool]:
    """The nonlinear helicopter's step response along one channel.

    Truth feedback, delay, servo lags and limits (:func:`snaphover.control.fly_truth`, one
    C++ call), starting ``step`` short of its hover target along the channel's axis (east,
    north, height up, heading).

    Parameters
    ----------
    channel : {"lateral", "longitudinal", "height", "yaw"}
    config : snaphover.ControllerConfig
        The gains flown.
    step : float
        The step, m or rad (yaw).
    horizon : float
        Simulated time, s.
    outer_period : float, optional
        The outer loop's period, s (default: the closed loop's frame period).

    Returns
    -------
    tuple
        ``(t, y, finite)``: times (s), the response normalised to go from 0 to 1, and whether
        the run stayed finite (if it diverged, y holds the samples up to that point).
    """
    from ..control import fly_truth

    defaults = _vehicle_defaults()
    outer_period = defaults["outer_period"] if outer_period is None else outer_period
    dt = defaults["dt"]

    offset = {"lateral": (0.0, -step, 0.0), "longitudinal": (-step, 0.0, 0.0), "height": (0.0, 0.0, step)}
    if channel == "yaw":
        hist = fly_truth(config, horizon, yaw_offset=-step, outer_period=outer_period, dt=dt)
        deviation = np.angle(np.exp(1j * hist["psi"]))
    else:
        hist = fly_truth(config, horizon, offset_ned=offset[channel], outer_period=outer_period, dt=dt)
        deviation = {"lateral": hist["y"], "longitudinal": hist["x"], "height": -hist["z"] - 1.0}[channel]
    y = 1.0 + deviation / step
    steps = int(round(horizon / dt))
    t = hist.t[:steps]
    return t, y[:steps], bool(hist.finite) and len(hist) > steps



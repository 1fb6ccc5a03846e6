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
    """ITAE of a unit step (error ``target - y``; ``target=0`` for a disturbance response),
    rectangle rule on the uniform grid ``t`` (t[0] = 0)."""
    dt = t[1] - t[0]
    return float(np.sum(t * np.abs(target - y)) * dt)


def damping_ratios(poles: np.ndarray) -> np.ndarray:
    """Damping ratio ``-Re s / |s|`` of each pole."""
    ratios: np.ndarray = -poles.real / np.maximum(np.abs(poles), 1e-300)
    return ratios


def itae_cost(
    spec: LoopSpec, gains: GainVector, min_damping: float = 0.0, _mats: Optional[_LoopMatrices] = None
) -> Tuple[float, float, float]:
    """``(cost, itae, max Re s)`` of one gain vector (in GAIN_ORDER). Unstable: cost
    ``1e3 + 1e3 * max Re s`` and itae inf; stable: the ITAE plus the damping penalty."""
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
    """``(t, y, finite)``: the nonlinear helicopter (truth feedback, delay, servo lags and
    limits; one C++ call) starting ``step`` short of its hover target along the channel's axis
    (east, north, height up, heading), normalised so that y goes from 0 to 1. If the run
    diverges, y holds the samples up to that point."""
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



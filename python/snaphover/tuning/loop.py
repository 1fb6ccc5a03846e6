"""The lifted discrete closed loop of one channel: the plant and servo lag discretised exactly at
the dynamics step, the delay line, the inner PID every step and the outer PID every camera
frame, both following cpp/control/pid.hpp (tests/test_tuning.py checks the law against the C++
Pid on random inputs). The servo lag, delay, dynamics step and frame period default to the
vehicle's HelicopterParams and the closed loop's ClosedLoopConfig."""
from __future__ import annotations

import dataclasses
import math
from typing import Dict, Optional, Sequence, Tuple, Union

import numpy as np
import scipy.linalg

from .._core import HelicopterParams  # the C++ type (the model module is imported where used)
from ..control import ControllerConfig
from .channels import _CASCADES, _INNER_SIGN, CHANNELS, SINGLE_CHANNELS, _check_channel, pid_names
from .plants import channel_model

#: A gain vector in gain_names order: a sequence of numbers or an array.
GainVector = Union[Sequence[float], np.ndarray]

#: What a tuning may minimise: the ITAE of a reference step or of a disturbance response.
OBJECTIVES = ("reference", "disturbance")
#: objective="disturbance": per single channel, (sign of the unit disturbance on the core model's
#: first state, scale of its ITAE). The disturbance is a unit step of the tracked output's
#: acceleration (yaw: 1 rad/s^2 of yaw acceleration, a main-rotor torque change; height: 1 m/s^2
#: of climb acceleration, a vertical gust's lift change), entering the plant directly, i.e. behind
#: the delay and lags the controller has to act through. The ITAE of the deviation (rad s^2 or
#: m s^2) is scaled by the second number, the acceleration a turbulence peak brings in W20 = 5
#: m/s (yaw ~5 rad/s^2, heave ~3 m/s^2 at the hover trim), so that the cost is of the order of the
#: reference-step ITAE and the damping penalty weighs the same against it.
DISTURBANCE: Dict[str, Tuple[float, float]] = {"yaw": (1.0, 5.0), "height": (-1.0, 3.0)}


def _vehicle_defaults() -> Dict[str, float]:
    """The servo lag and delay of the default vehicle, the closed loop's dynamics step and frame
    period: the one source of these numbers is the C++ defaults."""
    from .. import _core

    params, config = _core.HelicopterParams(), _core.ClosedLoopConfig()
    return {"servo_tau": params.servo_tau, "delay": params.servo_delay, "dt": config.dt,
            "outer_period": 1.0 / config.frame_rate}


@dataclasses.dataclass(frozen=True)
class LoopSpec:
    """Everything but the gains that defines one channel's closed loop (made by
    :func:`~snaphover.tuning.loop.loop_spec`; times in s)."""

    channel: str
    a: np.ndarray  # 4x4 [vel, rate, angle, flap]
    b: np.ndarray  # 4, cyclic input
    source: str
    servo_tau: float = dataclasses.field(default_factory=lambda: _vehicle_defaults()["servo_tau"])
    delay: float = dataclasses.field(default_factory=lambda: _vehicle_defaults()["delay"])
    dt: float = dataclasses.field(default_factory=lambda: _vehicle_defaults()["dt"])
    outer_period: float = dataclasses.field(default_factory=lambda: _vehicle_defaults()["outer_period"])
    horizon: float = 10.0
    inner_tau_d: float = 0.0
    outer_tau_d: float = 0.0
    outer_latency: int = 0  #: outer-loop measurement latency in outer periods (camera frames)
    objective: str = "reference"  #: "reference" (unit reference step) or "disturbance" (see DISTURBANCE)

    @property
    def disturbance(self) -> bool:
        """Whether the objective is the disturbance response."""
        return self.objective == "disturbance"

    @property
    def delay_steps(self) -> int:
        """The delay in dynamics steps."""
        return int(round(self.delay / self.dt))

    @property
    def outer_steps(self) -> int:
        """The outer period in dynamics steps."""
        return int(round(self.outer_period / self.dt))


def loop_spec(
    channel: str,
    *,
    source: str = "model",
    servo_tau: Optional[float] = None,
    delay: Optional[float] = None,
    dt: Optional[float] = None,
    outer_period: Optional[float] = None,
    horizon: float = 10.0,
    base: Optional[ControllerConfig] = None,
    outer_latency: int = 0,
    objective: str = "reference",
    params: Optional[HelicopterParams] = None,
) -> LoopSpec:
    """Validate the settings and build the channel's :class:`~snaphover.tuning.loop.LoopSpec`.

    Parameters
    ----------
    channel : {"lateral", "longitudinal", "height", "yaw"}
    source : {"model", "paper", "auto"}, default "model"
        The linear plant (:func:`~snaphover.tuning.plants.channel_model`).
    servo_tau, delay : float, optional
        Servo lag (> 0) and delay (>= 0, a whole number of dt), s (default: the vehicle's).
    dt, outer_period : float, optional
        Dynamics step and outer period, s, > 0, the period a whole number of dt (default: the
        closed loop's dynamics step and frame period, ``ClosedLoopConfig``).
    horizon : float, default 10
        ITAE horizon, s (at least two outer periods).
    base : snaphover.ControllerConfig, optional
        Where the derivative filter constants come from (default: the shipped configuration).
    outer_latency : int, default 0
        Outer measurement latency, 0 to 10 outer periods (cascades only).
    objective : {"reference", "disturbance"}, default "reference"
        The disturbance objective is for the height and yaw channels.
    params : snaphover.HelicopterParams, optional
        The vehicle (default the default one): its linearisation, servo lag and delay (0 on
        the height and yaw channels when its ``delay_rotor_and_tail`` is off).

    Returns
    -------
    LoopSpec

    Raises
    ------
    ValueError
        For a bad setting, naming it.
    """
    _check_channel(channel)
    defaults = _vehicle_defaults()
    if params is not None:
        undelayed = channel in SINGLE_CHANNELS and not params.delay_rotor_and_tail
        defaults = dict(defaults, servo_tau=params.servo_tau, delay=0.0 if undelayed else params.servo_delay)
    servo_tau = defaults["servo_tau"] if servo_tau is None else servo_tau
    delay = defaults["delay"] if delay is None else delay
    dt = defaults["dt"] if dt is None else dt
    outer_period = defaults["outer_period"] if outer_period is None else outer_period
    for name, value in (("servo_tau", servo_tau), ("dt", dt), ("outer_period", outer_period), ("horizon", horizon)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be positive and finite, got {value!r}")
    if not (isinstance(delay, (int, float)) and math.isfinite(delay) and delay >= 0):
        raise ValueError(f"delay must be non-negative and finite, got {delay!r}")
    n_outer = outer_period / dt
    if abs(n_outer - round(n_outer)) > 1e-9 or round(n_outer) < 1:
        raise ValueError(f"outer_period ({outer_period}) must be a whole number of dt ({dt})")
    n_delay = delay / dt
    if abs(n_delay - round(n_delay)) > 1e-6:
        raise ValueError(f"delay ({delay}) must be a whole number of dt ({dt})")
    if not (isinstance(outer_latency, (int, np.integer)) and not isinstance(outer_latency, bool) and 0 <= outer_latency <= 10):
        raise ValueError(f"outer_latency must be an int in [0, 10] (outer periods), got {outer_latency!r}")
    if outer_latency and channel in SINGLE_CHANNELS:
        raise ValueError(f"outer_latency applies to the cascaded channels only, not {channel!r}")
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
    if objective == "disturbance" and channel not in SINGLE_CHANNELS:
        raise ValueError(f"objective='disturbance' is defined for the {tuple(SINGLE_CHANNELS)} channels, not {channel!r}")
    if horizon < 2 * outer_period:
        raise ValueError(f"horizon ({horizon}) must cover at least two outer periods")
    base = ControllerConfig.default() if base is None else base
    names = pid_names(channel)
    a, b, used = channel_model(channel, source, params)
    return LoopSpec(
        channel, a, b, used, float(servo_tau), float(delay), float(dt), float(outer_period),
        float(horizon), getattr(base, names[0]).tau_d, getattr(base, names[-1]).tau_d if len(names) > 1 else 0.0,
        int(outer_latency), str(objective),
    )


def pid_rows(kp: float, ki: float, kd: float, tau_d: float, dt: float, error_row: np.ndarray,
             rate_row: np.ndarray, integral_index: int, filtered_index: int
             ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The PID law of ``cpp/control/pid.hpp`` as linear maps of a loop state X.

    One update with a measured error rate and no limits, with the integrator at
    ``integral_index`` of X and the filtered rate at ``filtered_index``; the error is
    ``error_row @ X``, the error rate ``rate_row @ X``::

        I+ = I + dt e,   D+ = a D + (1 - a) de  (a = tau_d / (tau_d + dt)),   u = kp e + ki I+ + kd D+

    tests/test_tuning.py runs these rows against the C++ ``Pid`` on random inputs.

    Parameters
    ----------
    kp, ki, kd, tau_d : float
        The gains and the derivative filter's time constant (s).
    dt : float
        The update interval, s.
    error_row, rate_row : numpy.ndarray
        Rows over X of the error and of the error rate.
    integral_index, filtered_index : int
        Where X holds I and D.

    Returns
    -------
    tuple of numpy.ndarray
        The rows of ``(I+, D+, u)`` over X.
    """
    a = tau_d / (tau_d + dt)
    i_row = dt * np.asarray(error_row, dtype=float)
    i_row[integral_index] += 1.0
    d_row = (1.0 - a) * np.asarray(rate_row, dtype=float)
    d_row[filtered_index] += a
    u_row = kp * np.asarray(error_row, dtype=float) + ki * i_row + kd * d_row
    return i_row, d_row, u_row


class _LoopMatrices:
    """The gain-independent parts: the exact ZOH plant+servo step and index bookkeeping.

    Plant states: the channel's core model (4 states for the cascades, 2 for height and yaw),
    the servo lag output, and the tracked output (position, height or heading), which
    integrates a combination of the core states.
    """

    def __init__(self, spec: LoopSpec):
        self.spec = spec
        nc = spec.a.shape[0]
        n_p = nc + 2
        self.i_servo, self.i_out = nc, nc + 1
        ac = np.zeros((n_p, n_p))
        ac[:nc, :nc] = spec.a
        ac[:nc, self.i_servo] = spec.b
        ac[self.i_servo, self.i_servo] = -1.0 / spec.servo_tau
        cascade = spec.channel in _CASCADES
        # Rows over the plant states: the inner loop's measured value and rate, the outer
        # loop's velocity, and the tracked output's derivative.
        self.c_angle, self.c_rate, self.c_vel = np.zeros(n_p), np.zeros(n_p), np.zeros(n_p)
        if cascade:  # [vel, rate, angle, flap]; output = position, d/dt = vel
            self.c_angle[2], self.c_rate[1], self.c_vel[0] = 1.0, 1.0, 1.0
            ac[self.i_out, 0] = 1.0
        elif spec.channel == "height":  # [w, rotor speed]; output h, dh/dt = -w
            self.c_angle[self.i_out], self.c_rate[0] = 1.0, -1.0
            ac[self.i_out, 0] = -1.0
        else:  # yaw: [r, tail thrust]; output psi, dpsi/dt = r
            self.c_angle[self.i_out], self.c_rate[0] = 1.0, 1.0
            ac[self.i_out, 0] = 1.0
        bc = np.zeros(n_p)
        bc[self.i_servo] = 1.0 / spec.servo_tau
        # The disturbance input (objective "disturbance"): a unit acceleration of the tracked
        # output, i.e. r' += 1 rad/s^2 (yaw) or a climb acceleration of 1 m/s^2 (w' -= 1, height).
        bdist = np.zeros(n_p)
        if spec.channel in SINGLE_CHANNELS:
            bdist[0] = DISTURBANCE[spec.channel][0]
        aug = np.zeros((n_p + 2, n_p + 2))
        aug[:n_p, :n_p] = ac
        aug[:n_p, n_p] = bc
        aug[:n_p, n_p + 1] = bdist
        e = scipy.linalg.expm(aug * spec.dt)
        self.n_p = n_p
        self.ad, self.bd, self.bdist = e[:n_p, :n_p], e[:n_p, n_p], e[:n_p, n_p + 1]
        self.nd = spec.delay_steps
        # X = [plant, delay line (nd, oldest first), I_in, D_in, I_out, D_out, cmd]
        self.i_delay = n_p
        self.i_iin = n_p + self.nd
        self.i_din, self.i_iout, self.i_dout, self.i_cmd = self.i_iin + 1, self.i_iin + 2, self.i_iin + 3, self.i_iin + 4
        # Outer measurement latency: shift registers of past positions and velocities.
        self.latency = spec.outer_latency if spec.channel in _CASCADES else 0
        self.i_pbuf = self.i_iin + 5
        self.i_vbuf = self.i_pbuf + self.latency
        self.n = self.i_vbuf + self.latency

    def _embed(self, row: np.ndarray) -> np.ndarray:
        out = np.zeros(self.n)
        out[: self.n_p] = row
        return out

    def lifted(self, gains: GainVector) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(Phi, gamma, M, m)``: X at the next outer instant = Phi X + gamma r; the outputs at
        the N dynamics steps of a period = M X + m r (X at the period's start, before the outer
        update)."""
        spec = self.spec
        cascade = spec.channel in _CASCADES
        kp_i, ki_i, kd_i = gains[:3]
        n, dt, T = self.n, spec.dt, spec.outer_period
        # Inner PID + plant step F (no reference input).
        f = np.zeros((n, n))
        # e = cmd - measured, the error rate = -(measured rate); c = s * PID output
        e_row = -self._embed(self.c_angle)
        e_row[self.i_cmd] = 1.0
        i_row, d_row, u_row = pid_rows(kp_i, ki_i, kd_i, spec.inner_tau_d, dt, e_row, -self._embed(self.c_rate),
                                       self.i_iin, self.i_din)
        c_row = _INNER_SIGN[spec.channel] * u_row
        n_p = self.n_p
        f[:n_p, :n_p] = self.ad
        if self.nd > 0:
            f[:n_p, self.i_delay] = self.bd  # the oldest command reaches the servo
            for j in range(self.nd - 1):
                f[self.i_delay + j, self.i_delay + j + 1] = 1.0
            f[self.i_delay + self.nd - 1] = c_row
        else:
            f[:n_p] += np.outer(self.bd, c_row)
        f[self.i_iin] = i_row
        f[self.i_din] = d_row
        for idx in (self.i_iout, self.i_dout, self.i_cmd) + tuple(range(self.i_pbuf, self.n)):
            f[idx, idx] = 1.0
        # Outer jump J, j (the reference r enters here).
        jm = np.eye(n)
        jv = np.zeros(n)
        if cascade:
            kp_o, ki_o, kd_o = gains[3:6]
            # The measured position and velocity: now, or `latency` outer periods ago.
            pos_now, vel_now = np.eye(n)[self.i_out], self._embed(self.c_vel)
            lat = self.latency
            if lat:
                pos_meas, vel_meas = np.eye(n)[self.i_pbuf], np.eye(n)[self.i_vbuf]
                for buf, now in ((self.i_pbuf, pos_now), (self.i_vbuf, vel_now)):
                    for j in range(lat - 1):
                        jm[buf + j] = np.eye(n)[buf + j + 1]
                    jm[buf + lat - 1] = now
            else:
                pos_meas, vel_meas = pos_now, vel_now
            # The PID on [X, r]: e = r - pos, the error rate = -vel (the last column is r's).
            e_ext = np.append(-pos_meas, 1.0)
            rate_ext = np.append(-vel_meas, 0.0)
            i_ext, d_ext, u_ext = pid_rows(kp_o, ki_o, kd_o, spec.outer_tau_d, T, e_ext, rate_ext, self.i_iout,
                                           self.i_dout)
            jm[self.i_iout], jv[self.i_iout] = i_ext[:n], i_ext[n]
            jm[self.i_dout], jv[self.i_dout] = d_ext[:n], d_ext[n]
            sign = CHANNELS[spec.channel][2]
            jm[self.i_cmd] = sign * u_ext[:n]
            jv[self.i_cmd] = sign * u_ext[n]
        else:  # single loop: the inner PID tracks the reference itself
            jm[self.i_cmd] = 0.0
            jv[self.i_cmd] = 0.0 if spec.disturbance else 1.0
            jm[self.i_iout] = 0.0  # unused outer states: deadbeat, not spurious z = 1 poles
            jm[self.i_dout] = 0.0
        # Lift over one outer period.
        steps = spec.outer_steps
        big_m = np.empty((steps, n))
        small_m = np.empty(steps)
        p, q = jm, jv  # state after the jump, as a map of X and r
        g = np.zeros(n)  # the disturbance, a constant input of the plant
        if spec.disturbance:
            g[:n_p] = self.bdist
        for i in range(steps):
            big_m[i] = p[self.i_out]
            small_m[i] = q[self.i_out]
            p, q = f @ p, f @ q + g
        return p, q, big_m, small_m


def _poles(phi: np.ndarray, period: float) -> Tuple[np.ndarray, np.ndarray]:
    z = np.linalg.eigvals(phi)
    z = z[np.abs(z) > 1e-10]  # the delay line's and held states' deadbeat modes (z = 0)
    s = np.log(z.astype(complex)) / period
    order = np.argsort(-s.real)
    return s[order], z[order]


def _simulate(spec: LoopSpec, mats: _LoopMatrices, gains: GainVector) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    phi, gamma, big_m, small_m = mats.lifted(gains)
    periods = int(math.ceil(spec.horizon / spec.outer_period - 1e-9))
    states = np.empty((periods, mats.n))
    x = np.zeros(mats.n)
    for k in range(periods):
        states[k] = x
        x = phi @ x + gamma
        if not np.all(np.isfinite(x)):
            states[k + 1 :] = np.nan
            break
    y = (states @ big_m.T + small_m).reshape(-1)
    steps = int(round(spec.horizon / spec.dt))
    y = y[:steps]
    t = np.arange(steps) * spec.dt
    return t, y, phi



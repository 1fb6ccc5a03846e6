"""ITAE gain tuning of the cascaded attitude/position PIDs with Nelder–Mead (paper Fig 3).

For one horizontal channel the closed loop is built from the linear hover model of paper
eq 7/8, state ``[velocity, rate, angle, flapping]`` with the cyclic as input,

* ``"lateral"``:      ``[v, p, phi, b]``,   roll PID (inner) + ``y`` PID (outer),
* ``"longitudinal"``: ``[u, q, theta, a]``, pitch PID (inner) + ``x`` PID (outer),

plus the position (the integral of the velocity), the servo lag ``1/(tau_a s + 1)`` and the
transport delay ``Td``. It is simulated in discrete time exactly as the C++ closed loop runs
it: plant and servo lag discretised exactly (zero-order hold) at the dynamics step ``dt``
(1 kHz), the delay as a shift register of ``round(Td/dt)`` samples, the inner PID every
step, the outer PID every ``outer_period`` (the camera frame, 20 ms) with its output held,
and both PIDs following the law of ``cpp/control/pid.hpp`` line for line (measured rate as
the D input, backward-Euler derivative filter, integral updated before the output). The
output limits and anti-windup clamps are not modelled: a unit step at the tuned gains stays
well inside them (the result reports the peak commands so you can check).

Because the loop is linear and periodic with the outer period ``T``, its state at the outer
instants obeys ``X[m+1] = Phi X[m] + gamma r``. The step response is computed by iterating
that lifted map (one 51-state matrix-vector product per 20 ms), so one evaluation takes a
few milliseconds. :attr:`TuningResult.closed_loop_poles` are the exact continuous-time
equivalents ``s = ln(z)/T`` of the non-zero eigenvalues ``z`` of ``Phi`` (no Padé
approximation is involved: the delay is part of the discrete state); the loop is stable
iff every ``Re s < 0``.

The cost is ``ITAE = sum_k t_k |1 - y_k| dt`` over a finite horizon (default 10 s) for a
unit position step, minimised over the logarithms of the six gains with
``scipy.optimize.minimize(method="Nelder-Mead")``; an unstable candidate costs
``1e3 + 1e3 * max Re s`` (large, but still sloped towards stability).

Two choices beyond the paper, both adjustable:

* ``min_damping`` (default 0.3): a stable candidate whose least-damped closed-loop pole has
  damping ratio ``zeta < min_damping`` pays ``10 (min_damping - zeta)`` on top of its ITAE.
  Pure ITAE of the position happily accepts attitude modes at ~20 rad/s with zeta ~ 0.1,
  which the position barely shows but which ring in turbulence; ``min_damping=0`` gives the
  paper's pure criterion.
* ``bounds`` (default :data:`DEFAULT_BOUNDS`): box bounds on each gain. The integral gains
  have floors (inner 0.05, outer 0.01): on a disturbance-free step ITAE drives them to zero,
  and the shipped controller keeps some integral action for trim errors and steady wind. The
  height kp is capped at 150 (rad/s)/m (see DEFAULT_BOUNDS for why).

The height and yaw loops (``channel="height"`` / ``"yaw"``) are single PIDs at the dynamics
rate on the model's ``[w, Omega]`` resp. ``[r, Y_tr]`` blocks (the paper gives no model for
them); their tuned gains are only their ``inner_*`` gains.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import time
import warnings
from typing import Dict, Optional, Sequence, Tuple

import numpy as np
import scipy.linalg
import scipy.optimize

from .control import ControllerConfig, PidGains

__all__ = [
    "CHANNELS",
    "INITIAL_GAINS",
    "DEFAULT_BOUNDS",
    "GAIN_ORDER",
    "LoopSpec",
    "TuningResult",
    "channel_model",
    "loop_spec",
    "itae_cost",
    "tune_itae",
    "nonlinear_step_response",
    "NONLINEAR_STEP",
]

#: cascaded channel -> (inner PID name, outer PID name, sign of the attitude command per unit
#: outer output)
CHANNELS: Dict[str, Tuple[str, str, float]] = {
    "lateral": ("roll", "y", +1.0),  # +right error -> roll right
    "longitudinal": ("pitch", "x", -1.0),  # +forward error -> nose down
}
_CASCADES = tuple(CHANNELS)
#: single-loop channels -> their PID (the inner_* gains; no outer loop)
SINGLE_CHANNELS: Dict[str, str] = {"height": "height", "yaw": "yaw"}
ALL_CHANNELS = _CASCADES + tuple(SINGLE_CHANNELS)
# Sign of the servo command per unit PID output (cascaded.hpp: tail = trim - PID_yaw).
_INNER_SIGN = {"lateral": 1.0, "longitudinal": 1.0, "height": 1.0, "yaw": -1.0}

GAIN_ORDER = ("inner_kp", "inner_ki", "inner_kd", "outer_kp", "outer_ki", "outer_kd")

#: Hand-set starting gains (loop-shaping estimates: inner crossover ~10 rad/s on
#: L_b/(s (s + L_b/122.4)) resp. M_a/(s (s + M_a/122.4)), outer ~2 rad/s on g/s^2; height
#: ~2 rad/s on Z_Omega/(s (s - Z_w)); yaw ~5 rad/s on N_Y/s^2). They stabilise every channel
#: with the servo lag and delay; tune_itae starts here unless told.
INITIAL_GAINS: Dict[str, Dict[str, float]] = {
    "lateral": {"inner_kp": 0.08, "inner_ki": 0.2, "inner_kd": 0.006, "outer_kp": 0.4, "outer_ki": 0.05, "outer_kd": 0.35},
    "longitudinal": {"inner_kp": 0.15, "inner_ki": 0.3, "inner_kd": 0.02, "outer_kp": 0.4, "outer_ki": 0.05, "outer_kd": 0.35},
    "height": {"inner_kp": 60.0, "inner_ki": 10.0, "inner_kd": 30.0},
    "yaw": {"inner_kp": 0.01, "inner_ki": 0.002, "inner_kd": 0.002},
}

#: Box bounds (low, high) on each gain during the search, per channel. The integral gains
#: have floors so that the tuned loops keep integral action (see the module doc).
DEFAULT_BOUNDS: Dict[str, Dict[str, Tuple[float, float]]] = {
    "lateral": {"inner_kp": (1e-3, 10.0), "inner_ki": (0.05, 10.0), "inner_kd": (1e-4, 1.0),
                "outer_kp": (1e-3, 20.0), "outer_ki": (0.01, 5.0), "outer_kd": (1e-3, 10.0)},
    # Height: kp <= 150 (rad/s)/m, i.e. a 10 cm error asks for at most 15 rad/s (5 % of the hover
    # rotor speed). A stiffer height loop holds the height better in turbulence but swings the
    # heading more: holding the height against a vertical gust makes the rotor see the gust's
    # full inflow, and the main-rotor torque's inflow sensitivity (~3.4 rad/s^2 per m/s) is not
    # measured by the feedforward. Ideal drivetrain, W20 = 5 m/s, truth feedback, 20 s, seeds 0-2, heading / height
    # range: kp 150 (kd 50): 14-33 deg / 0.32-0.58 m; kp 300, kd 120: 14-42 deg / 0.21-0.31 m
    # (objective="disturbance" gives kp ~310, ki ~445, kd ~90: 18-45 deg / 0.23-0.31 m). The tail
    # channel's 40 ms delay + 29 ms servo + 50 ms motor lag is what limits the yaw loop.
    "height": {"inner_kp": (0.1, 150.0), "inner_ki": (3.0, 1e4), "inner_kd": (0.01, 1e4)},
    "yaw": {"inner_kp": (1e-5, 1.0), "inner_ki": (5e-4, 1.0), "inner_kd": (1e-6, 1.0)},
}
DEFAULT_BOUNDS["longitudinal"] = dict(DEFAULT_BOUNDS["lateral"])

#: Why a default bound may bind (the tuned gain then sits on it, on purpose). ITAE of a
#: disturbance-free reference step rewards no integral action at all, so the integral floors bind
#: whenever the step alone decides; the floors keep the integral action the shipped controller
#: needs for trim errors and a steady wind. The height kp cap trades height against heading: with
#: the DC-motor drivetrain every rotor-speed change also yaws the fuselage by the reaction
#: I_r Omega' (SPEC 3.1), so a stiffer height loop swings the heading more.
BOUND_REASONS: Dict[str, str] = {
    "inner_ki": "integral floor: a reference step's ITAE drives integral gains to zero; the floor keeps "
                "integral action for trim errors and a steady wind",
    "outer_ki": "integral floor: a reference step's ITAE drives integral gains to zero; the floor keeps "
                "integral action for trim errors and a steady wind",
    "height.inner_kp": "height kp cap (150 (rad/s)/m): a stiffer height loop swings the heading more "
                       "(rotor torque and the drivetrain's spin-up reaction); see DEFAULT_BOUNDS",
}


def bounds_that_bind(result: "TuningResult", rtol: float = 1e-6) -> Dict[str, str]:
    """The gains of a tuning result that sit on a default bound, with the reason that bound binds
    (``BOUND_REASONS``; "no reason recorded" means the bound should be widened)."""
    bounds = DEFAULT_BOUNDS[result.channel]
    out: Dict[str, str] = {}
    for name, value in zip(gain_names(result.channel), result.gain_vector):
        low, high = bounds[name]
        if math.isclose(value, low, rel_tol=rtol) or math.isclose(value, high, rel_tol=rtol):
            side = "lower" if math.isclose(value, low, rel_tol=rtol) else "upper"
            reason = BOUND_REASONS.get(f"{result.channel}.{name}", BOUND_REASONS.get(name, "no reason recorded"))
            out[name] = f"{side} bound {low if side == 'lower' else high:g}: {reason}"
    return out


def gain_names(channel: str) -> Tuple[str, ...]:
    """The tuned gains of a channel, in order (six for the cascades, three otherwise)."""
    return GAIN_ORDER if _check_channel(channel) in _CASCADES else GAIN_ORDER[:3]


def pid_names(channel: str) -> Tuple[str, ...]:
    """The ControllerConfig PIDs a channel tunes: (inner, outer) or (single,)."""
    if _check_channel(channel) in _CASCADES:
        return CHANNELS[channel][:2]
    return (SINGLE_CHANNELS[channel],)


DAMPING_PENALTY = 10.0

# Paper eq 7/8 (SPEC section 3).
_PAPER_A = {
    "longitudinal": np.array([[0, 0, -9.81, -9.81], [0, 0, 0, 834], [0, 1, 0, 0], [0.468, -1, 0, -122.4]], float),
    "lateral": np.array([[0, 0, 9.81, 9.81], [0, 0, 0, 4117], [0, 1, 0, 0], [-0.468, -1, 0, -122.4]], float),
}
_PAPER_B = np.array([0.0, 0.0, 0.0, 122.4])

UNSTABLE_COST = 1e3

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


def _check_channel(channel: str) -> str:
    if channel not in ALL_CHANNELS:
        raise ValueError(f"channel must be one of {ALL_CHANNELS}, got {channel!r}")
    return channel


def channel_model(channel: str, source: str = "auto") -> Tuple[np.ndarray, np.ndarray, str]:
    """The channel's 4-state linear hover model ``(A, B, source_used)``.

    ``source="model"`` takes it from the nonlinear model's own linearisation about the hover
    trim (``snaphover.Helicopter().linearize(trim)``); ``"paper"`` uses paper eq 7/8;
    ``"auto"`` (default) the model when the dynamics module is built, else the paper's.
    """
    _check_channel(channel)
    if source not in ("auto", "model", "paper"):
        raise ValueError(f"source must be 'auto', 'model' or 'paper', got {source!r}")
    if channel in SINGLE_CHANNELS and source == "paper":
        raise ValueError(f"the paper gives no linear model for the {channel} channel; use source='model'")
    if source in ("auto", "model") or channel in SINGLE_CHANNELS:
        try:
            a, b = _linearized_channel(channel)
            return a, b, "model"
        except (ImportError, AttributeError, NotImplementedError) as err:
            if source == "model":
                raise RuntimeError(f"the model's linearisation is not available: {err}") from err
    return _PAPER_A[channel].copy(), _PAPER_B.copy(), "paper"


@functools.lru_cache(maxsize=1)
def _hover_linearization():
    from .model import Helicopter

    heli = Helicopter()
    return heli.linearize(heli.trim_hover())


_SINGLE_BLOCKS = {"height": (("w", "rotor_speed"), "rotor_speed"), "yaw": (("r", "tail_thrust"), "tail_thrust")}
#: The blocks for the dc_motor drivetrain (SPEC 3.1), whose fuselage feels the motor's reaction:
#: the yaw block keeps the rotor speed, which the yaw rate moves (the shaft balance
#: I_r (Omega' - r') = Q_m - Q_mr) and which moves the motor torque on the fuselage; the height
#: block's rotor speed is the shaft's own response with the fuselage held in heading by the yaw
#: loop (row Omega minus row r of the Jacobians).
_SINGLE_BLOCKS_DC = {"height": (("w", "rotor_speed"), "rotor_speed"),
                     "yaw": (("r", "tail_thrust", "rotor_speed"), "tail_thrust")}


def _linearized_channel(channel: str) -> Tuple[np.ndarray, np.ndarray]:
    lin = _hover_linearization()
    if channel in _CASCADES:
        block = lin.lateral if channel == "lateral" else lin.longitudinal
        return np.array(block.A, dtype=float), np.array(block.B, dtype=float).reshape(4)
    full_a, full_b = np.array(lin.A, dtype=float), np.array(lin.B, dtype=float)
    dc_motor = _hover_drivetrain() == "dc_motor"
    if dc_motor:
        omega, r = lin.states.index("rotor_speed"), lin.states.index("r")
        if channel == "height":
            full_a[omega] -= full_a[r]
            full_b[omega] -= full_b[r]
    states, inp = (_SINGLE_BLOCKS_DC if dc_motor else _SINGLE_BLOCKS)[channel]
    idx = [lin.states.index(x) for x in states]
    a = full_a[np.ix_(idx, idx)]
    b = full_b[idx, lin.inputs.index(inp)]
    return a, b


def _hover_drivetrain() -> str:
    from .model import HelicopterParams

    return HelicopterParams().drivetrain


@dataclasses.dataclass(frozen=True)
class LoopSpec:
    """Everything but the gains that defines one channel's closed loop."""

    channel: str
    a: np.ndarray  # 4x4 [vel, rate, angle, flap]
    b: np.ndarray  # 4, cyclic input
    source: str
    servo_tau: float = 0.029
    delay: float = 0.040
    dt: float = 1e-3
    outer_period: float = 0.02
    horizon: float = 10.0
    inner_tau_d: float = 0.0
    outer_tau_d: float = 0.0
    outer_latency: int = 0  #: outer-loop measurement latency in outer periods (camera frames)
    objective: str = "reference"  #: "reference" (unit reference step) or "disturbance" (see DISTURBANCE)

    @property
    def disturbance(self) -> bool:
        return self.objective == "disturbance"

    @property
    def delay_steps(self) -> int:
        return int(round(self.delay / self.dt))

    @property
    def outer_steps(self) -> int:
        return int(round(self.outer_period / self.dt))


def loop_spec(
    channel: str,
    *,
    source: str = "auto",
    servo_tau: float = 0.029,
    delay: float = 0.040,
    dt: float = 1e-3,
    outer_period: float = 0.02,
    horizon: float = 10.0,
    base: Optional[ControllerConfig] = None,
    outer_latency: int = 0,
    objective: str = "reference",
) -> LoopSpec:
    """Validates the settings and builds the channel's :class:`LoopSpec` (the derivative
    filter constants come from ``base``, default the shipped configuration)."""
    _check_channel(channel)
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
    a, b, used = channel_model(channel, source)
    return LoopSpec(
        channel, a, b, used, float(servo_tau), float(delay), float(dt), float(outer_period),
        float(horizon), getattr(base, names[0]).tau_d, getattr(base, names[-1]).tau_d if len(names) > 1 else 0.0,
        int(outer_latency), str(objective),
    )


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

    def lifted(self, gains: Sequence[float]) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(Phi, gamma, M, m)``: X at the next outer instant = Phi X + gamma r; the outputs at
        the N dynamics steps of a period = M X + m r (X at the period's start, before the outer
        update)."""
        spec = self.spec
        cascade = spec.channel in _CASCADES
        kp_i, ki_i, kd_i = gains[:3]
        n, dt, T = self.n, spec.dt, spec.outer_period
        # Inner PID + plant step F (no reference input).
        a_i = spec.inner_tau_d / (spec.inner_tau_d + dt)
        f = np.zeros((n, n))
        # e = cmd - measured; I+ = I + dt e; D+ = a D + (1 - a)(-rate); c = s (kp e + ki I+ + kd D+)
        e_row = -self._embed(self.c_angle)
        e_row[self.i_cmd] = 1.0
        i_row = np.zeros(n)
        i_row[self.i_iin] = 1.0
        i_row += dt * e_row
        d_row = -(1.0 - a_i) * self._embed(self.c_rate)
        d_row[self.i_din] = a_i
        c_row = _INNER_SIGN[spec.channel] * (kp_i * e_row + ki_i * i_row + kd_i * d_row)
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
            a_o = spec.outer_tau_d / (spec.outer_tau_d + T)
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
            # e = r - pos; I+ = I + T e; D+ = a D + (1 - a)(-vel); out = kp e + ki I+ + kd D+
            jm[self.i_iout] -= T * pos_meas
            jv[self.i_iout] = T
            jm[self.i_dout] = -(1.0 - a_o) * vel_meas
            jm[self.i_dout, self.i_dout] += a_o
            out_row = -kp_o * pos_meas + ki_o * jm[self.i_iout] + kd_o * jm[self.i_dout]
            out_const = kp_o + ki_o * jv[self.i_iout]
            sign = CHANNELS[spec.channel][2]
            jm[self.i_cmd] = sign * out_row
            jv[self.i_cmd] = sign * out_const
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


def _simulate(spec: LoopSpec, mats: _LoopMatrices, gains: Sequence[float]):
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


def itae(t: np.ndarray, y: np.ndarray, target: float = 1.0) -> float:
    """ITAE of a unit step (error ``target - y``; ``target=0`` for a disturbance response),
    rectangle rule on the uniform grid ``t`` (t[0] = 0)."""
    dt = t[1] - t[0]
    return float(np.sum(t * np.abs(target - y)) * dt)


def damping_ratios(poles: np.ndarray) -> np.ndarray:
    """Damping ratio ``-Re s / |s|`` of each pole."""
    return -poles.real / np.maximum(np.abs(poles), 1e-300)


def itae_cost(
    spec: LoopSpec, gains: Sequence[float], min_damping: float = 0.0, _mats: Optional[_LoopMatrices] = None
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
    channel: str, config: ControllerConfig, step: float, horizon: float, outer_period: float = 0.02
) -> Tuple[np.ndarray, np.ndarray, bool]:
    """``(t, y, finite)``: the nonlinear helicopter (truth feedback, delay, servo lags and
    limits; one C++ call) starting ``step`` short of its hover target along the channel's axis
    (east, north, height up, heading), normalised so that y goes from 0 to 1. If the run
    diverges, y holds the samples up to that point."""
    from .control import fly_truth

    offset = {"lateral": (0.0, -step, 0.0), "longitudinal": (-step, 0.0, 0.0), "height": (0.0, 0.0, step)}
    if channel == "yaw":
        hist = fly_truth(config, horizon, yaw_offset=-step, outer_period=outer_period)
        deviation = np.angle(np.exp(1j * hist["psi"]))
    else:
        hist = fly_truth(config, horizon, offset_ned=offset[channel], outer_period=outer_period)
        deviation = {"lateral": hist["y"], "longitudinal": hist["x"], "height": -hist["z"] - 1.0}[channel]
    y = 1.0 + deviation / step
    steps = int(round(horizon / 1e-3))
    t = hist.t[:steps]
    return t, y[:steps], bool(hist.finite) and len(hist) > steps


@dataclasses.dataclass
class TuningResult:
    """Outcome of :func:`tune_itae`."""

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
        """The tuned gains in :func:`gain_names` order."""
        return _vector(self.channel, self.gains)

    @property
    def damping(self) -> float:
        """Smallest damping ratio among the closed-loop poles."""
        return float(damping_ratios(self.closed_loop_poles).min())

    @property
    def stable(self) -> bool:
        return bool(np.all(self.closed_loop_poles.real < 0))

    def step_response(self, initial: bool = False) -> Tuple[np.ndarray, np.ndarray]:
        """``(t, y)``: position response (1 = the step) of the tuned (or the initial) loop,
        sampled at the dynamics rate over the tuning horizon."""
        gains = self.gain_vector if not initial else _vector(self.channel, self.initial_gains)
        if self.evaluate == "nonlinear":
            config = _apply(self.channel, gains, self.base)
            t, y, _ = nonlinear_step_response(self.channel, config, self.step, self.spec.horizon, self.spec.outer_period)
            return t, y
        spec = dataclasses.replace(self.spec, objective="reference")
        t, y, _ = _simulate(spec, _LoopMatrices(spec), gains)
        return t, y

    @property
    def objective(self) -> str:
        """What .itae scores: "reference" (a unit step of the reference) or "disturbance"."""
        return self.spec.objective

    def disturbance_response(self, initial: bool = False) -> Tuple[np.ndarray, np.ndarray]:
        """``(t, y)``: deviation of the tracked output (rad or m) after a unit step of its
        acceleration (1 rad/s^2 of yaw, 1 m/s^2 of climb; :data:`DISTURBANCE`), on the linear
        loop; height and yaw channels only."""
        gains = self.gain_vector if not initial else _vector(self.channel, self.initial_gains)
        spec = dataclasses.replace(self.spec, objective="disturbance")
        t, y, _ = _simulate(spec, _LoopMatrices(spec), gains)
        return t, y

    def settling_time(self, band: float = 0.02, initial: bool = False) -> float:
        """Time after which the step response stays within ``band`` of 1 (inf if never)."""
        t, y = self.step_response(initial=initial)
        outside = np.nonzero(np.abs(y - 1.0) > band)[0]
        if outside.size == 0:
            return 0.0
        last = outside[-1]
        return math.inf if last + 1 >= t.size else float(t[last + 1])

    def apply(self, config: Optional[ControllerConfig] = None) -> ControllerConfig:
        """A copy of ``config`` (default: the shipped one) with this channel's tuned gains."""
        out = (ControllerConfig.default() if config is None else config).copy()
        for name, g in self.gains.items():
            setattr(out, name, g)
        return out


def _vector(channel: str, gains: Dict[str, PidGains]) -> np.ndarray:
    return np.array([v for name in pid_names(channel) for v in (gains[name].kp, gains[name].ki, gains[name].kd)])


def _pid_dict(channel: str, vector: Sequence[float], base: ControllerConfig) -> Dict[str, PidGains]:
    out = {}
    for i, name in enumerate(pid_names(channel)):
        g = getattr(base.copy(), name)
        g.kp, g.ki, g.kd = (float(v) for v in vector[3 * i : 3 * i + 3])
        out[name] = g
    return out


def _apply(channel: str, vector: Sequence[float], base: ControllerConfig) -> ControllerConfig:
    out = base.copy()
    for name, g in _pid_dict(channel, vector, base).items():
        setattr(out, name, g)
    return out


def _parse_x0(channel: str, x0) -> np.ndarray:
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
    x0=None,
    *,
    maxiter: int = 1500,
    xatol: float = 1e-3,
    fatol: float = 1e-6,
    step: float = 0.3,
    min_damping: float = 0.3,
    bounds: Optional[Dict[str, Tuple[float, float]]] = None,
    horizon: float = 10.0,
    servo_tau: float = 0.029,
    delay: float = 0.040,
    dt: float = 1e-3,
    outer_period: float = 0.02,
    outer_latency: int = 0,
    source: str = "auto",
    base: Optional[ControllerConfig] = None,
    progress: bool = True,
    evaluate: str = "linear",
    step_size: Optional[float] = None,
    objective: str = "reference",
) -> TuningResult:
    """Tunes the inner attitude and outer position PIDs of one channel for minimum ITAE.

    Parameters
    ----------
    channel: ``"lateral"`` (roll + y PIDs) or ``"longitudinal"`` (pitch + x PIDs).
    x0: starting gains: ``None`` (:data:`INITIAL_GAINS`), a dict by GAIN_ORDER name (missing
        ones from INITIAL_GAINS) or six numbers ``(inner kp, ki, kd, outer kp, ki, kd)``.
    maxiter, xatol, fatol: Nelder–Mead options (xatol in log-gain units).
    step: initial simplex size in log-gain units (0.3 = factor 1.35 per gain).
    min_damping: soft floor on the closed-loop damping ratio (0: pure ITAE); see the module doc.
    bounds: per-gain (low, high) by GAIN_ORDER name, merged over :data:`DEFAULT_BOUNDS`;
        ``x0`` must lie inside them.
    horizon: ITAE horizon, s. servo_tau, delay: servo lag and transport delay, s.
    dt, outer_period: dynamics step and outer (camera) period, s.
    outer_latency: age of the outer loop's position and velocity measurements, in outer
        periods (0: the current state, as with truth feedback; 1: one camera frame, as when
        the image of frame k is processed and used at frame k + 1). Cascaded channels only.
    source: linear model source, see :func:`channel_model`.
    base: configuration providing the derivative filters and the non-tuned fields of the
        returned gains (default: the shipped configuration).
    progress: show a tqdm bar.
    evaluate: ``"linear"`` (default, a few ms per candidate) or ``"nonlinear"``: each
        candidate that the linear loop finds stable is flown on the nonlinear helicopter
        (truth feedback, delay, servo lags and limits, :func:`snaphover.control.fly_truth`;
        ~20 ms per candidate) for a step of ``step_size`` (default :data:`NONLINEAR_STEP`),
        and the ITAE of its normalised response is the cost; a run that diverges costs
        ``1e3 + 1e3 * (fraction of the horizon not flown)``. The poles stay the linear ones.
    objective: ``"reference"`` (default): ITAE of a unit reference step; ``"disturbance"``
        (height and yaw): ITAE of the deviation after a unit step of the output's acceleration
        entering at the plant, i.e. disturbance rejection (scaled as :data:`DISTURBANCE` says);
        .step_response() stays the reference step, .disturbance_response() gives this one.

    The search is deterministic (Nelder–Mead, fixed initial simplex).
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
                     objective=objective)
    mats = _LoopMatrices(spec)
    t0 = time.perf_counter()
    if evaluate not in ("linear", "nonlinear"):
        raise ValueError(f"evaluate must be 'linear' or 'nonlinear', got {evaluate!r}")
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
        t, y, finite = nonlinear_step_response(channel, _apply(channel, gains, base), float(step_size),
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
    def callback(intermediate_result) -> None:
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
        step=1.0 if evaluate == "linear" else float(step_size),
        base=base,
        spec=spec,
        nit=int(res.nit),
        nfev=int(res.nfev),
        elapsed=time.perf_counter() - t0,
        success=bool(res.success),
        message=str(res.message),
    )

"""The Revolutor H-610 flight-dynamics model: parameters, trim, linearisation, stepping.

The physics lives in C++ (``cpp/model/``; :ref:`model-rigid-body` and the sections around it);
this module gives it Python result objects.

State order (:data:`~snaphover.model.STATE_NAMES`): x, y, z (NED, m), u, v, w (body velocity, m/s), phi, theta,
psi (rad), p, q, r (body rates, rad/s), a, b (flapping, rad), rotor_speed (rad/s), tail_thrust
(N), then the four servo outputs servo_d_lon, servo_d_lat (rad), servo_rotor_speed (rad/s),
servo_tail_thrust (N). The first 16 (:data:`~snaphover.model.CONTINUOUS_STATE_NAMES`) are the continuous states
of the Jacobians.

Modelling choices beyond the paper (all settable in :class:`~snaphover.HelicopterParams`):

- Tail-rotor thrust follows its servoed command with a first-order lag tail_rotor_tau = 0.05 s.
- Servo limits (after the 40 ms delay and the 29 ms lag): cyclic +-0.2 rad at 10 rad/s, rotor
  speed 0..600 rad/s at 5000 rad/s^2, tail thrust +-0.5 N at 50 N/s. Use math.inf to switch a
  limit off (:ref:`model-actuators`).
- The thrust moment is the exact lever arm h_mr T sin(a) (to first order T h_mr a, as the
  paper's linear model has it).
- The tail thrust also acts as a side force, so hover trims at about -4.2 deg roll with b = 0.
- Ground contact (not in the paper): four skid points 0.05 m below the CG, spring-damper normal
  forces (2000 N/m, 12 N s/m in total) and viscous friction capped at mu = 0.5. Resting, the CG
  is skid_height - m g / k = 49.5 mm up. Off by default (``ground_contact=True`` to enable):
  the closed loop treats reaching the ground as a crash (:ref:`model-ground`).

Examples
--------
>>> import snaphover as sh
>>> heli = sh.Helicopter()
>>> trim = heli.trim_hover()          # hover at 1 m
>>> round(trim.rotor_speed)
302
>>> lin = heli.linearize(trim)
>>> lin.longitudinal.states
['u', 'q', 'theta', 'a']
>>> heli.reset(trim)
>>> hist = heli.run(1000)             # 1 s at 1 kHz, trim controls held
>>> hist["theta"].shape
(1001,)
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _checks, _core
from ._core import Controls, HelicopterParams, HelicopterState, RotorConstants, RotorOutputs, Trim

#: The 20 recorded states: the 16 continuous states, then the four servo outputs (the columns
#: of :class:`~snaphover.model.StateHistory` and of :meth:`~snaphover.model.Helicopter.record`).
STATE_NAMES: List[str] = list(_core.STATE_NAMES)
#: The 16 continuous states, the order of the Jacobians and of :attr:`~snaphover.model.Helicopter.state_vector`.
CONTINUOUS_STATE_NAMES: List[str] = list(_core.CONTINUOUS_STATE_NAMES)
#: The four inputs (the controls at the rotor): d_lon, d_lat (rad), rotor_speed (rad/s),
#: tail_thrust (N).
INPUT_NAMES: List[str] = list(_core.INPUT_NAMES)

#: The states of the decoupled longitudinal model (paper eq 7).
LONGITUDINAL_STATES = ["u", "q", "theta", "a"]
#: The states of the decoupled lateral model (paper eq 8).
LATERAL_STATES = ["v", "p", "phi", "b"]

__all__ = [
    "Controls",
    "HelicopterParams",
    "HelicopterState",
    "RotorConstants",
    "RotorOutputs",
    "Trim",
    "Helicopter",
    "LinearModel",
    "Linearization",
    "StateHistory",
    "STATE_NAMES",
    "CONTINUOUS_STATE_NAMES",
    "INPUT_NAMES",
    "paper_models",
    "hover_report",
    "format_hover_report",
]


@dataclass
class LinearModel:
    """A continuous-time linear model xdot = A x + B u of deviations from a trim.

    Parameters
    ----------
    A : numpy.ndarray
        (n, n) state matrix, in the units of ``states`` per s.
    B : numpy.ndarray
        (n, m) input matrix.
    states : list of str
        The n state names (:data:`~snaphover.model.STATE_NAMES` spelling).
    inputs : list of str
        The m input names (:data:`~snaphover.model.INPUT_NAMES` spelling).
    """

    A: np.ndarray
    B: np.ndarray
    states: List[str]
    inputs: List[str]

    def eigenvalues(self) -> np.ndarray:
        """The eigenvalues of A.

        Returns
        -------
        numpy.ndarray
            Complex, 1/s, sorted by descending real part.
        """
        ev = np.linalg.eigvals(self.A)
        return ev[np.lexsort((ev.imag, -ev.real))]

    def to_dict(self) -> Dict[str, object]:
        """The model as JSON-ready data.

        Returns
        -------
        dict
            ``states``, ``inputs``, ``A`` and ``B`` (nested lists) and ``eigenvalues`` as
            ``[real, imag]`` pairs (1/s).
        """
        ev = self.eigenvalues()
        return {
            "states": list(self.states),
            "inputs": list(self.inputs),
            "A": self.A.tolist(),
            "B": self.B.tolist(),
            "eigenvalues": [[float(e.real), float(e.imag)] for e in ev],
        }

    def __repr__(self) -> str:
        with np.printoptions(precision=4, suppress=True):
            return f"LinearModel(states={self.states}, inputs={self.inputs},\nA=\n{self.A},\nB=\n{self.B})"


@dataclass
class Linearization:
    """Jacobians of the nonlinear model about a trim (:ref:`model-trim`).

    Made by :meth:`~snaphover.model.Helicopter.linearize`. ``full`` has the 16 continuous states and the four
    controls at the rotor (servo outputs); ``longitudinal`` ([u, q, theta, a], input d_lon)
    and ``lateral`` ([v, p, phi, b], input d_lat) are its decoupled blocks, the models of
    paper eq 7 and 8. The servo dynamics (delay ``servo_delay``, lag ``servo_tau``) sit in
    front of every input.

    Parameters
    ----------
    full : snaphover.model.LinearModel
        All 16 continuous states (:data:`~snaphover.model.CONTINUOUS_STATE_NAMES`), 4 inputs.
    longitudinal, lateral : snaphover.model.LinearModel
        The decoupled 4-state blocks.
    trim : snaphover.Trim
        The trim it was taken about.
    servo_tau : float
        The servo lag, s.
    servo_delay : float
        The servo delay, s (a whole number of dynamics steps).
    """

    full: LinearModel
    longitudinal: LinearModel
    lateral: LinearModel
    trim: Trim
    servo_tau: float
    servo_delay: float

    @property
    def A(self) -> np.ndarray:
        """The (16, 16) state matrix of ``full``."""
        return self.full.A

    @property
    def B(self) -> np.ndarray:
        """The (16, 4) input matrix of ``full``."""
        return self.full.B

    @property
    def states(self) -> List[str]:
        """The state names of ``full`` (:data:`~snaphover.model.CONTINUOUS_STATE_NAMES`)."""
        return self.full.states

    @property
    def inputs(self) -> List[str]:
        """The input names of ``full`` (:data:`~snaphover.model.INPUT_NAMES`)."""
        return self.full.inputs


def _block(A: np.ndarray, B: np.ndarray, states: Sequence[str], inp: str) -> LinearModel:
    idx = [CONTINUOUS_STATE_NAMES.index(s) for s in states]
    j = INPUT_NAMES.index(inp)
    return LinearModel(A[np.ix_(idx, idx)].copy(), B[idx, j : j + 1].copy(), list(states), [inp])


def paper_models() -> Dict[str, LinearModel]:
    """The decoupled hover models as printed in the paper (eq 7 and 8), for comparison.

    Returns
    -------
    dict
        ``{"longitudinal": LinearModel, "lateral": LinearModel}``, states [u, q, theta, a]
        and [v, p, phi, b], inputs d_lon and d_lat (rad).

    Examples
    --------
    >>> from snaphover.model import paper_models
    >>> float(paper_models()["lateral"].A[1, 3])      # L_b, 1/s^2
    4117.0
    """
    lon_A = np.array([[0, 0, -9.81, -9.81], [0, 0, 0, 834.0], [0, 1, 0, 0], [0.468, -1, 0, -122.4]])
    lat_A = np.array([[0, 0, 9.81, 9.81], [0, 0, 0, 4117.0], [0, 1, 0, 0], [-0.468, -1, 0, -122.4]])
    B = np.array([[0.0], [0.0], [0.0], [122.4]])
    return {
        "longitudinal": LinearModel(lon_A, B.copy(), list(LONGITUDINAL_STATES), ["d_lon"]),
        "lateral": LinearModel(lat_A, B.copy(), list(LATERAL_STATES), ["d_lat"]),
    }


class StateHistory:
    """States recorded by :meth:`~snaphover.model.Helicopter.run`: row 0 is the state before the first step.

    ``hist["theta"]`` or ``hist.theta`` is one column; ``hist.t`` the times (s); ``hist.data``
    the (rows, 20) array in :data:`~snaphover.model.STATE_NAMES` order. ``hist.finite`` is False when the run
    stopped early at a non-finite state (then ``steps_done < steps_requested``).

    Parameters
    ----------
    t : numpy.ndarray
        (rows,) times, s.
    data : numpy.ndarray
        (rows, 20) states, :data:`~snaphover.model.STATE_NAMES` order.
    steps_requested : int
        The steps the run was asked for (rows - 1 when it completed).

    Attributes
    ----------
    t : numpy.ndarray
        (rows,) times, s.
    data : numpy.ndarray
        (rows, 20) states.
    names : list of str
        :data:`~snaphover.model.STATE_NAMES`.
    steps_requested, steps_done : int
        Steps asked for and taken.
    finite : bool
        Whether the last row is finite.
    """

    #: Why the run stopped: set on the histories of :func:`snaphover.control.fly_truth` only.
    status: str

    def __init__(self, t: np.ndarray, data: np.ndarray, steps_requested: int):
        self.t = t
        self.data = data
        self.names = STATE_NAMES
        self.steps_requested = steps_requested
        self.steps_done = data.shape[0] - 1
        self.finite = bool(np.isfinite(data[-1]).all())

    def __getitem__(self, name: str) -> np.ndarray:
        """One state's column by name; KeyError for a name not in :data:`~snaphover.model.STATE_NAMES`."""
        try:
            return self.data[:, STATE_NAMES.index(name)]
        except ValueError:
            raise KeyError(f"no state named {name!r}; states are {STATE_NAMES}") from None

    def __getattr__(self, name: str) -> np.ndarray:
        if name in STATE_NAMES:
            return self[name]
        raise AttributeError(name)

    def __len__(self) -> int:
        return int(self.data.shape[0])

    def to_dict(self) -> Dict[str, np.ndarray]:
        """The columns by name, with the times as ``"t"``.

        Returns
        -------
        dict
            ``{"t": times, name: column, ...}``, numpy arrays of shape (rows,).
        """
        out = {"t": self.t}
        out.update({n: self.data[:, i] for i, n in enumerate(STATE_NAMES)})
        return out

    def __repr__(self) -> str:
        return f"StateHistory({len(self)} rows, t = {self.t[0]:.4g} .. {self.t[-1]:.4g} s, finite={self.finite})"


ControlsLike = Union[Controls, Sequence[float], np.ndarray]


def _controls_array(controls: ControlsLike) -> np.ndarray:
    if isinstance(controls, Controls):
        return np.asarray(controls.to_array(), dtype=float)
    try:
        arr = np.asarray(controls, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"controls must be numbers [d_lon, d_lat, rotor_speed, tail_thrust], got {controls!r}") from None
    if not np.isfinite(arr).all():
        raise ValueError("controls must be finite")
    return arr


def _one_command(controls: ControlsLike, name: str = "controls") -> Controls:
    """One command: a Controls or exactly 4 values (3 values are a mistake, not a zero tail
    thrust)."""
    if isinstance(controls, Controls):
        return controls
    arr = _controls_array(controls)
    if arr.shape != (4,):
        raise ValueError(f"{name} must be 4 values [d_lon, d_lat, rotor_speed, tail_thrust], got shape {arr.shape}")
    return Controls(*arr)


class Helicopter:
    """The nonlinear H-610 with its state (:ref:`model-rigid-body`, :ref:`model-rotor`).

    It starts level at rest on its skids with the rotor stopped (with ``ground_contact`` off,
    the default, it then falls through z = 0); ``reset(trim)`` puts it in a trim.
    ``step(controls, wind_ned)`` advances one RK4 step; ``run(n, controls, wind_ned)`` advances
    n steps in one C++ call (GIL released) and returns a :class:`~snaphover.model.StateHistory`. It holds the
    C++ model, :attr:`core`, and adds NumPy checks, state histories and named linearisations.
    One call at a time: a call from another thread while :meth:`run` goes on raises
    RuntimeError.

    Parameters
    ----------
    params : snaphover.HelicopterParams, optional
        The vehicle (default: ``HelicopterParams()``).
    dt : float, optional
        The dynamics step, s (> 0; default the core's, 0.001); the servo delay must be a whole
        number of steps.

    Raises
    ------
    ValueError
        For a bad step.

    Examples
    --------
    >>> import snaphover as sh
    >>> heli = sh.Helicopter()
    >>> heli.reset(heli.trim_hover(height=1.0))
    >>> hist = heli.run(500, wind_ned=(1.0, 0.0, 0.0))     # 0.5 s in a 1 m/s north wind
    >>> bool(hist.finite), hist.data.shape
    (True, (501, 20))
    >>> float(hist["x"][-1]) > 0                           # blown north
    True
    """

    def __init__(self, params: Optional[HelicopterParams] = None, dt: Optional[float] = None) -> None:
        params = params if params is not None else HelicopterParams()
        self._core = _core.Helicopter(params) if dt is None else _core.Helicopter(params, dt)

    @property
    def core(self) -> _core.Helicopter:
        """The C++ model this object drives."""
        return self._core

    # -- what the model is and where it is ----------------------------------------------------
    @property
    def params(self) -> HelicopterParams:
        """A copy of the parameters."""
        return self._core.params

    @property
    def constants(self) -> _core.RotorConstants:
        """The rotor constants derived from the parameters."""
        return self._core.constants

    @property
    def dt(self) -> float:
        """The dynamics step, s."""
        return self._core.dt

    @property
    def delay_steps(self) -> int:
        """The servo delay in dynamics steps."""
        return self._core.delay_steps

    @property
    def time(self) -> float:
        """Simulated time, s."""
        return self._core.time

    @property
    def steps(self) -> int:
        """Steps taken since the last reset."""
        return self._core.steps

    @property
    def running(self) -> bool:
        """True while :meth:`run` is in progress on another thread."""
        return self._core.running

    @property
    def state(self) -> HelicopterState:
        """The full state (a copy)."""
        return self._core.state

    @property
    def state_vector(self) -> NDArray[np.float64]:
        """The 16 continuous states (:data:`~snaphover.model.CONTINUOUS_STATE_NAMES`)."""
        return np.asarray(self._core.state_vector)

    def record(self) -> NDArray[np.float64]:
        """The current values of :data:`~snaphover.model.STATE_NAMES`, shape (20,)."""
        return np.asarray(self._core.record())

    def state_is_finite(self) -> bool:
        """Whether every state is finite."""
        return self._core.state_is_finite()

    def on_ground(self) -> bool:
        """True while a skid touches the ground (with ``ground_contact`` on)."""
        return self._core.on_ground()

    def resting_on_ground(self) -> HelicopterState:
        """The state at rest on the skids, level, rotor stopped."""
        return self._core.resting_on_ground()

    # -- forces and trim ----------------------------------------------------------------------
    def derivatives(self, x: ArrayLike, u: ArrayLike,
                    wind_ned: ArrayLike = (0.0, 0.0, 0.0)) -> NDArray[np.float64]:
        """The continuous dynamics xdot = f(x, u, wind), independent of the current state.

        Parameters
        ----------
        x : array_like
            (16,) continuous state, :data:`~snaphover.model.CONTINUOUS_STATE_NAMES` order.
        u : array_like
            (4,) servo outputs, :data:`~snaphover.model.INPUT_NAMES` order (rad, rad, rad/s, N).
        wind_ned : array_like, default (0, 0, 0)
            (3,) wind, NED, m/s.

        Returns
        -------
        numpy.ndarray
            (16,) time derivatives of ``x``.
        """
        return np.asarray(self._core.derivatives(np.asarray(x, dtype=float), np.asarray(u, dtype=float),
                                                 np.asarray(wind_ned, dtype=float)))

    def rotor_outputs(self, wind_ned: Optional[ArrayLike] = None) -> RotorOutputs:
        """Forces, moments and rotor quantities of the current state.

        Parameters
        ----------
        wind_ned : array_like, optional
            (3,) wind, NED, m/s (default: the last step's).

        Returns
        -------
        snaphover.model.RotorOutputs
        """
        if wind_ned is None:
            return self._core.rotor_outputs()
        return self._core.rotor_outputs(np.asarray(wind_ned, dtype=float))

    def specific_force_body(self, wind_ned: Optional[ArrayLike] = None) -> NDArray[np.float64]:
        """What an ideal accelerometer at the CG reads.

        Parameters
        ----------
        wind_ned : array_like, optional
            (3,) wind, NED, m/s (default: the last step's).

        Returns
        -------
        numpy.ndarray
            (3,) specific force, body axes, m/s^2: about (0, 0, -g) in hover.
        """
        if wind_ned is None:
            return np.asarray(self._core.specific_force_body())
        return np.asarray(self._core.specific_force_body(np.asarray(wind_ned, dtype=float)))

    def trim_hover(self, height: float = _core.HOVER_HEIGHT, yaw: float = 0.0,
                   wind_ned: ArrayLike = (0.0, 0.0, 0.0)) -> Trim:
        """The hover trim: zero ground velocity and body rates (:ref:`model-trim`).

        Solves for rotor speed, tail thrust, roll, pitch, flapping and cyclic (Newton). Does not
        depend on or change the current state.

        Parameters
        ----------
        height : float, default 1
            Height of the CG above the ground, m (> 0).
        yaw : float, default 0
            Heading, rad.
        wind_ned : array_like, default (0, 0, 0)
            (3,) steady wind, NED, m/s.

        Returns
        -------
        snaphover.Trim

        Raises
        ------
        RuntimeError
            If the vehicle cannot hover there (no trim found).

        Examples
        --------
        >>> import math
        >>> import snaphover as sh
        >>> heli = sh.Helicopter()
        >>> calm = heli.trim_hover(height=1.0)
        >>> round(math.degrees(calm.roll), 1)    # the tail rotor's side force, balanced
        -4.2
        >>> windy = heli.trim_hover(height=1.0, wind_ned=(2.0, 0.0, 0.0))
        >>> windy.rotor_speed < calm.rotor_speed  # translational lift
        True
        >>> windy.residual < 1e-9
        True
        """
        return self._core.trim_hover(height, yaw, np.asarray(wind_ned, dtype=float))

    def reset(self, state: Union[Trim, HelicopterState, None] = None, delay_fill: Optional[ControlsLike] = None) -> None:
        """Reset the state, the delay line, the servo outputs and the time (to 0).

        Parameters
        ----------
        state : snaphover.Trim or snaphover.HelicopterState, optional
            A trim (its controls fill the delay line), a state, or None: level at rest on the
            ground (:meth:`resting_on_ground`).
        delay_fill : snaphover.Controls or sequence of float, optional
            With a state: the commands that fill the delay line (4 values; default the
            state's servo outputs).

        Raises
        ------
        ValueError
            For ``delay_fill`` that is not 4 finite values.
        """
        if isinstance(state, Trim):
            self._core.reset(state)
            return
        if state is None:
            state = self.resting_on_ground()
        if delay_fill is None:
            delay_fill = state.servo
        self._core.reset(state, _one_command(delay_fill, "delay_fill"))

    def step(self, controls: ControlsLike, wind_ned: Sequence[float] = (0.0, 0.0, 0.0)) -> bool:
        """One RK4 step of :attr:`dt`.

        Parameters
        ----------
        controls : snaphover.Controls or sequence of float
            The command entering the servo delay: a Controls or 4 values (d_lon, d_lat in
            rad, rotor_speed in rad/s, tail_thrust in N).
        wind_ned : sequence of float, default (0, 0, 0)
            (3,) wind over the step, NED, m/s.

        Returns
        -------
        bool
            False once the state is no longer finite.

        Raises
        ------
        ValueError
            For controls that are not 4 finite values.
        """
        return self._core.step(_one_command(controls), np.asarray(wind_ned, dtype=float))

    def run(
        self,
        n: int,
        controls: Optional[ControlsLike] = None,
        wind_ned: Optional[Union[Sequence[float], np.ndarray]] = None,
    ) -> StateHistory:
        """Advance ``n`` steps in one C++ call (the GIL released) and record them.

        Parameters
        ----------
        n : int
            Steps, >= 0.
        controls : snaphover.Controls or array_like, optional
            One command held (a Controls or 4 values) or an (n, 4) array, one row per step
            (rad, rad, rad/s, N); default: hold the current servo outputs.
        wind_ned : array_like, optional
            (3,) constant or (n, 3) per-step wind, NED, m/s; default calm.

        Returns
        -------
        StateHistory
            n + 1 rows; fewer, with ``finite`` False, if the state diverged.

        Raises
        ------
        ValueError
            For a negative ``n``, or controls or wind of the wrong shape or not finite.
        """
        t0 = self.time
        done, data = self._core._run(*self._run_args(n, controls, wind_ned), True)
        t = t0 + self.dt * np.arange(data.shape[0])
        return StateHistory(t, data, n)

    def advance(
        self,
        n: int,
        controls: Optional[ControlsLike] = None,
        wind_ned: Optional[Union[Sequence[float], np.ndarray]] = None,
    ) -> int:
        """Like :meth:`run` but records nothing.

        Returns
        -------
        int
            The steps taken (fewer than ``n`` only if the state diverged).
        """
        done, _ = self._core._run(*self._run_args(n, controls, wind_ned), False)
        return int(done)

    def _run_args(
        self,
        n: int,
        controls: Optional[ControlsLike],
        wind_ned: Optional[Union[Sequence[float], np.ndarray]],
    ) -> Tuple[int, np.ndarray, Optional[np.ndarray]]:
        n = _checks.count("n", n)
        cmd = np.asarray(self.state.servo.to_array()) if controls is None else _controls_array(controls)
        wind = None if wind_ned is None else np.asarray(wind_ned, dtype=float)
        if wind is not None and not np.isfinite(wind).all():
            raise ValueError("wind_ned must be finite")
        return n, cmd, wind

    def copy(self) -> "Helicopter":
        """An independent copy: parameters, state, delay line, servo outputs and time."""
        other = type(self)(self.params, self.dt)
        other._core._assign(self._core)
        return other

    __copy__ = copy

    def __deepcopy__(self, memo: Dict[int, Any]) -> "Helicopter":
        return self.copy()

    def __getitem__(self, name: str) -> float:
        """The current value of one state by name (:data:`~snaphover.model.STATE_NAMES`); KeyError otherwise."""
        try:
            return float(self.record()[STATE_NAMES.index(name)])
        except ValueError:
            raise KeyError(f"no state named {name!r}; states are {STATE_NAMES}") from None

    def state_dict(self) -> Dict[str, float]:
        """The current values by name, ``{name: float}`` for :data:`~snaphover.model.STATE_NAMES`."""
        return dict(zip(STATE_NAMES, map(float, self.record())))

    def linearize(self, trim: Optional[Trim] = None) -> Linearization:
        """Central-difference Jacobians of the continuous dynamics about a trim (:ref:`model-trim`).

        Parameters
        ----------
        trim : snaphover.Trim, optional
            Default: :meth:`trim_hover` at 1 m.

        Returns
        -------
        Linearization
            The full model and its decoupled longitudinal and lateral blocks (paper eq 7
            and 8).

        Examples
        --------
        >>> import snaphover as sh
        >>> lin = sh.Helicopter().linearize()
        >>> lin.A.shape, lin.lateral.states
        ((16, 16), ['v', 'p', 'phi', 'b'])
        >>> bool(lin.longitudinal.eigenvalues().real.max() > 0)  # the hover is unstable
        True
        """
        if trim is None:
            trim = self.trim_hover()
        jac = self._core._linearize(trim)
        A, B = np.array(jac.A), np.array(jac.B)
        full = LinearModel(A, B, list(CONTINUOUS_STATE_NAMES), list(INPUT_NAMES))
        return Linearization(
            full=full,
            longitudinal=_block(A, B, LONGITUDINAL_STATES, "d_lon"),
            lateral=_block(A, B, LATERAL_STATES, "d_lat"),
            trim=trim,
            servo_tau=self.params.servo_tau,
            servo_delay=self.delay_steps * self.dt,
        )


# ---- the `snaphover linearize` report ----------------------------------------------------
def hover_report(params: Optional[HelicopterParams] = None, height: float = _core.HOVER_HEIGHT) -> Dict[str, Any]:
    """Trim in hover, linearise, and compare the decoupled models with paper eq 7/8.

    What ``snaphover linearize`` reports.

    Parameters
    ----------
    params : snaphover.HelicopterParams, optional
        The vehicle (default: the default one).
    height : float, default 1
        Hover height, m.

    Returns
    -------
    dict
        JSON-ready: the trim, each decoupled model (states, input, A, B, eigenvalues) and
        its largest deviation from the paper as a fraction of the tolerance 1 % + 0.01
        (<= 1 means every entry is within tolerance).
    """
    heli = Helicopter(params)
    trim = heli.trim_hover(height=height)
    lin = heli.linearize(trim)
    paper = paper_models()
    report: Dict[str, Any] = {
        "trim": {
            "height_m": height,
            "rotor_speed_rad_s": trim.rotor_speed,
            "rotor_speed_rpm": trim.rotor_speed * 60 / (2 * np.pi),
            "roll_rad": trim.roll,
            "pitch_rad": trim.pitch,
            "flap_a_rad": trim.flap_a,
            "flap_b_rad": trim.flap_b,
            "tail_thrust_N": trim.tail_thrust,
            "controls": dict(zip(INPUT_NAMES, map(float, trim.controls.to_array()))),
            "residual": trim.residual,
        },
        "servo": {"tau_s": lin.servo_tau, "delay_s": lin.servo_delay},
    }
    for name in ("longitudinal", "lateral"):
        model: LinearModel = getattr(lin, name)
        ref = paper[name]
        tol = 0.01 * np.abs(ref.A) + 0.01
        tol_b = 0.01 * np.abs(ref.B) + 0.01
        worst = max(float(np.max(np.abs(model.A - ref.A) / tol)), float(np.max(np.abs(model.B - ref.B) / tol_b)))
        entry = model.to_dict()
        entry["paper_eigenvalues"] = [[float(e.real), float(e.imag)] for e in ref.eigenvalues()]
        entry["paper_deviation_over_tolerance"] = worst
        report[name] = entry
    return report


def format_hover_report(report: Mapping[str, Any]) -> str:
    """Human-readable text of :func:`~snaphover.model.hover_report`.

    Parameters
    ----------
    report : dict
        What :func:`~snaphover.model.hover_report` returns.

    Returns
    -------
    str
    """
    t = report["trim"]
    lines = [
        "snaphover: Revolutor H-610 linearised about hover (paper eq 7 and 8)",
        f"trim at {t['height_m']:.2f} m: rotor speed {t['rotor_speed_rad_s']:.2f} rad/s ({t['rotor_speed_rpm']:.0f} RPM), "
        f"roll {np.degrees(t['roll_rad']):.2f} deg (tail-rotor side force {t['tail_thrust_N']:.4f} N), "
        f"residual {t['residual']:.1e}",
        f"controls at the rotor; every channel has a {report['servo']['delay_s'] * 1e3:.0f} ms delay and a "
        f"{report['servo']['tau_s'] * 1e3:.0f} ms servo lag in front of it",
    ]
    for name, eq in (("longitudinal", 7), ("lateral", 8)):
        m = report[name]
        A, B = np.array(m["A"]), np.array(m["B"])
        states = m["states"]
        lines.append("")
        lines.append(f"{name} model (paper eq {eq}): x = [{', '.join(states)}], input {m['inputs'][0]}")
        lines.append("          " + "".join(f"{s:>11}" for s in states) + f"{'B':>11}")
        for i, s in enumerate(states):
            lines.append(f"  d{s:<6}/dt" + "".join(f"{v:11.4g}" for v in A[i]) + f"{B[i, 0]:11.4g}")
        ev = "  ".join(_format_eig(re, im) for re, im in m["eigenvalues"])
        lines.append(f"  eigenvalues (1/s): {ev}")
        unstable = [(re, im) for re, im in m["eigenvalues"] if re > 0]
        if unstable:
            re, im = max(unstable, key=lambda e: e[1])
            lines.append(f"  unstable oscillation: {im / (2 * np.pi):.3f} Hz, doubling time {np.log(2) / re:.2f} s")
        dev = m["paper_deviation_over_tolerance"]
        verdict = "every entry within" if dev <= 1 else "OUTSIDE"
        lines.append(f"  vs paper: {verdict} 1 % + 0.01 (largest deviation {dev:.2f} of the tolerance)")
    return "\n".join(lines)


def _format_eig(re: float, im: float) -> str:
    if abs(im) < 1e-9:
        return f"{re:.4g}"
    return f"{re:.4g}{'+' if im >= 0 else '-'}{abs(im):.4g}j"

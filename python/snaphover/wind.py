"""Disturbances: Dryden turbulence (MIL-F-8785C, low altitude) and rotor vibration.

Both are small, immutable configuration objects with readable fields (:ref:`model-dryden`,
:ref:`model-vibration`); the numbers come from the C++ core (``cpp/env/``), so what you
sample here is exactly what the closed loop flies through. The C++ settings and generators
they hand out (:class:`~snaphover.wind.DrydenParams`, :class:`~snaphover.wind.DrydenScales`,
:class:`~snaphover.wind.DrydenGenerator`, :class:`~snaphover.wind.VibrationParams`,
:class:`~snaphover.wind.VibrationModel`) are documented here too.

Examples
--------
>>> import snaphover as sh
>>> gusts = sh.Dryden(w20=5.0, height=1.0, airspeed=5.0, seed=0).sample(5000, dt=0.01)
>>> gusts.shape
(5000, 3)
"""
from __future__ import annotations

import functools
import warnings
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _checks, _core
from ._core import DrydenGenerator, DrydenParams, DrydenScales, VibrationModel, VibrationParams

__all__ = ["Dryden", "Vibration", "DRYDEN_FIELDS", "VIBRATION_FIELDS", "Rng", "G", "hover_rotor_speed", "rotor_span",
           "DrydenParams", "DrydenScales", "DrydenGenerator", "VibrationParams", "VibrationModel"]

#: Standard gravity, m/s^2 (the core's, cpp/common/constants.hpp).
G: float = _core.STANDARD_GRAVITY

# The defaults of every field below are the C++ structs' (one home for each number), and so
# are the field lists.
_DRYDEN = _core.DrydenParams()
_VIBRATION = _core.VibrationParams()
#: The settings of :class:`~snaphover.wind.Dryden`, in order: the C++ struct's own list.
DRYDEN_FIELDS: Tuple[str, ...] = tuple(_core.DrydenParams.fields())
#: The settings of :class:`~snaphover.wind.Vibration`, in order: the C++ struct's own list.
VIBRATION_FIELDS: Tuple[str, ...] = tuple(_core.VibrationParams.fields())


@functools.lru_cache(maxsize=1)
def hover_rotor_speed() -> float:
    """The default vehicle's hover trim rotor speed at 1 m, rad/s (~301.6): the rotor frequency
    a standalone :class:`~snaphover.wind.Vibration` uses (the closed loop passes its own trim's)."""
    return float(_core.Helicopter().trim_hover().rotor_speed)


def rotor_span() -> float:
    """The default vehicle's rotor diameter 2R, m: the span of the rotational gusts."""
    return 2.0 * float(_core.HelicopterParams().rotor_radius)

#: The core's seeded generator (xoshiro256**, identical streams on every platform).
Rng = _core.Rng

ArrayLike = Union[float, Sequence[float], np.ndarray]


class Dryden:
    """Dryden turbulence, MIL-F-8785C low-altitude form (:ref:`model-dryden`).

    Gusts are (u, v, w): longitudinal (along the mean wind, or north), lateral (90 deg to the
    right, i.e. east for u north) and vertical (down), in m/s. The rotational gusts (p, q, r)
    (``rates=True``) are the rotation rates of the air about those axes, MIL-F-8785C:
    ``H_q = +(s/V)/(1 + 4b/(pi V) s) H_w``, ``H_r = -(s/V)/(1 + 3b/(pi V) s) H_v`` (the field
    convected past the vehicle along +u, as by the mean wind) and ``p`` from its own spectrum.
    Immutable: :meth:`replace` makes a changed copy.

    Parameters
    ----------
    w20 : float, default 5
        Wind speed at 20 ft (6.1 m), m/s (>= 0). The paper's "5 m/s mean wind at ground
        height" is ``w20=5``. Sets ``sigma_w = 0.1 * w20``.
    height : float, default 1
        Height above ground, m, 0 to 304.8 (1000 ft). The formulas use feet and raise heights
        below ``min_model_height`` to it.
    airspeed : float, default 5
        The vehicle's air speed, m/s (>= 0). The frozen turbulence field is convected past the
        vehicle at ``V = max(airspeed, abs(mean_wind_ned))`` (in hover the mean wind does the
        carrying).
    seed : int, default 0
        Seed of the core's generator, 0 to 2^64 - 1; the same seed gives the same series, bit
        for bit.
    mean_wind_ned : sequence of float, optional
        Steady wind (north, east, down), m/s (default calm; ``mean_wind=`` is its deprecated
        name). Not part of the gust: the closed loop adds it. Its horizontal direction sets
        the u axis (north when it is zero).
    span : float, optional
        The span b of the rotational gusts, m (> 0; default: the default vehicle's rotor
        diameter 2R, :func:`~snaphover.wind.rotor_span`; the closed loop uses its own vehicle's).
    convection : {"fixed", "airspeed"}, default "fixed"
        ``"fixed"``: V as above, for the whole run; ``"airspeed"``: V follows the vehicle's
        airspeed as it flies, at least ``airspeed_floor`` (the closed loop sets it each frame
        from the airspeed one frame earlier; a generator takes ``set_convection_speed``). The
        field is frozen in space: its filters are the V = 1 m/s ones in the distance flown,
        so at any constant V the spectrum is Dryden's at V.
    airspeed_floor : float, default 0.5
        The least convection speed with ``convection="airspeed"``, m/s, in (0, 1000].
    min_model_height : float, default 3.048
        The formulas' height floor, m: MIL-F-8785C's 10 ft, or 0 for the true height. Scale
        lengths and intensities both follow it.
    vertical_gusts, horizontal_gusts : bool, default True
        False switches the vertical gust w (through the rotor disc), resp. the horizontal
        gusts u, v, off; the others are unchanged, bit for bit.

    Raises
    ------
    ValueError
        For a bad value, naming the field.
    TypeError
        For both ``mean_wind_ned`` and ``mean_wind``.

    Examples
    --------
    >>> import snaphover as sh
    >>> d = sh.Dryden(w20=5.0, height=1.0, seed=3)
    >>> round(float(d.sigma[2]), 3)            # sigma_w = 0.1 w20, m/s
    0.5
    >>> gusts = d.sample(1000, dt=0.02, frame="ned", rates=True)
    >>> gusts.shape                            # (north, east, down) m/s, (p, q, r) rad/s
    (1000, 6)
    >>> bool((d.replace(seed=3).sample(10, 0.02) == d.sample(10, 0.02)).all())
    True
    """

    __slots__ = ("_params",)
    _params: _core.DrydenParams

    def __init__(
        self,
        w20: float = _DRYDEN.w20,
        height: float = _DRYDEN.height,
        airspeed: float = _DRYDEN.airspeed,
        seed: int = _DRYDEN.seed,
        mean_wind_ned: Optional[Sequence[float]] = None,
        span: Optional[float] = None,
        convection: str = _DRYDEN.convection.name,
        airspeed_floor: float = _DRYDEN.airspeed_floor,
        min_model_height: float = _DRYDEN.min_model_height,
        vertical_gusts: bool = _DRYDEN.vertical_gusts,
        horizontal_gusts: bool = _DRYDEN.horizontal_gusts,
        *,
        mean_wind: Optional[Sequence[float]] = None,
    ) -> None:
        if mean_wind is not None:  # the deprecated name of mean_wind_ned (one release)
            if mean_wind_ned is not None:
                raise TypeError("Dryden: give mean_wind_ned, not both it and its deprecated name mean_wind")
            warnings.warn("Dryden(mean_wind=) is deprecated: use mean_wind_ned=", DeprecationWarning, stacklevel=2)
            mean_wind_ned = mean_wind
        mean = np.asarray(_DRYDEN.mean_wind_ned if mean_wind_ned is None else mean_wind_ned, dtype=float)
        if mean.shape != (3,):
            raise ValueError(f"mean_wind_ned must have 3 components (north, east, down), got shape {mean.shape}")
        if convection not in _core.GustConvection.__members__:
            raise ValueError(f"convection must be one of {sorted(_core.GustConvection.__members__)}, "
                             f"got {convection!r}")
        for name, flag in (("vertical_gusts", vertical_gusts), ("horizontal_gusts", horizontal_gusts)):
            if not isinstance(flag, (bool, np.bool_)):
                raise ValueError(f"{name} must be True or False, got {flag!r}")
        p = _core.DrydenParams()
        p.w20 = _checks.number("w20", w20)
        p.height = _checks.number("height", height)
        p.airspeed = _checks.number("airspeed", airspeed)
        p.seed = _checks.seed(seed)
        p.mean_wind_ned = mean
        p.span = _checks.number("span", rotor_span() if span is None else span)
        p.convection = _core.GustConvection.__members__[convection]
        p.airspeed_floor = _checks.number("airspeed_floor", airspeed_floor)
        p.min_model_height = _checks.number("min_model_height", min_model_height)
        p.vertical_gusts, p.horizontal_gusts = bool(vertical_gusts), bool(horizontal_gusts)
        p.validate()  # ValueError naming the field
        object.__setattr__(self, "_params", p)

    # -- the settings, read from the C++ struct (immutable here) -------------------------
    @property
    def w20(self) -> float:
        """Wind speed at 20 ft (6.1 m), m/s."""
        return float(self._params.w20)

    @property
    def height(self) -> float:
        """Height above ground, m."""
        return float(self._params.height)

    @property
    def airspeed(self) -> float:
        """The vehicle's air speed, m/s."""
        return float(self._params.airspeed)

    @property
    def seed(self) -> int:
        """Seed of the generator."""
        return int(self._params.seed)

    @property
    def mean_wind_ned(self) -> Tuple[float, float, float]:
        """Steady wind (north, east, down), m/s."""
        x, y, z = (float(v) for v in self._params.mean_wind_ned)
        return (x, y, z)

    @property
    def span(self) -> float:
        """Span b of the rotational gusts, m."""
        return float(self._params.span)

    @property
    def convection(self) -> str:
        """``"fixed"`` or ``"airspeed"``."""
        return str(self._params.convection.name)

    @property
    def airspeed_floor(self) -> float:
        """The least convection speed with ``convection="airspeed"``, m/s."""
        return float(self._params.airspeed_floor)

    @property
    def min_model_height(self) -> float:
        """The formulas' height floor, m."""
        return float(self._params.min_model_height)

    @property
    def vertical_gusts(self) -> bool:
        """Whether the vertical gust w is on."""
        return bool(self._params.vertical_gusts)

    @property
    def horizontal_gusts(self) -> bool:
        """Whether the horizontal gusts u, v are on."""
        return bool(self._params.horizontal_gusts)

    def _fields(self) -> Dict[str, Any]:
        """The settings by name: the C++ struct's field list, as the constructor takes them."""
        return {name: getattr(self, name) for name in DRYDEN_FIELDS}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Dryden):
            return NotImplemented
        return self._fields() == other._fields()

    def __hash__(self) -> int:
        return hash(tuple(self._fields().items()))

    def __repr__(self) -> str:
        return "Dryden(" + ", ".join(f"{k}={v!r}" for k, v in self._fields().items()) + ")"

    def __reduce__(self) -> Tuple[Any, ...]:
        return (_dryden_from_fields, (tuple(self._fields().items()),))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Dryden is immutable: use d.replace({name}=...)")

    @property
    def mean_wind(self) -> Tuple[float, float, float]:
        """Deprecated name of ``mean_wind_ned`` (warns)."""
        warnings.warn("Dryden.mean_wind is deprecated: use Dryden.mean_wind_ned", DeprecationWarning, stacklevel=2)
        return self.mean_wind_ned

    # -- configuration -------------------------------------------------------------------
    @property
    def params(self) -> _core.DrydenParams:
        """The C++ :class:`~snaphover.wind.DrydenParams` (a fresh copy) the closed loop is configured with."""
        p = _core.DrydenParams()
        for name in DRYDEN_FIELDS:
            setattr(p, name, getattr(self._params, name))
        return p

    def replace(self, **changes: Any) -> "Dryden":
        """A copy with some fields changed, e.g. ``d.replace(seed=1)``.

        Parameters
        ----------
        **changes
            Fields of :data:`~snaphover.wind.DRYDEN_FIELDS` by name.

        Returns
        -------
        Dryden

        Raises
        ------
        TypeError
            For an unknown field.
        ValueError
            For a bad value, naming the field.
        """
        unknown = set(changes) - set(DRYDEN_FIELDS)
        if unknown:
            raise TypeError(f"Dryden has no field(s) {sorted(unknown)}; fields: {DRYDEN_FIELDS}")
        return Dryden(**{**self._fields(), **changes})

    # -- derived numbers -----------------------------------------------------------------
    @property
    def scales(self) -> _core.DrydenScales:
        """The derived :class:`~snaphover.wind.DrydenScales` (intensities, scale lengths, time constants)."""
        return _core.dryden_scales(self.params)

    @property
    def sigma(self) -> np.ndarray:
        """Intensities (sigma_u, sigma_v, sigma_w), m/s."""
        return np.array(self.scales.sigma)

    @property
    def scale_lengths(self) -> np.ndarray:
        """Scale lengths (L_u, L_v, L_w), m."""
        return np.array(self.scales.scale_length)

    @property
    def time_constants(self) -> np.ndarray:
        """L / V for (u, v, w), s."""
        return np.array(self.scales.time_constant)

    @property
    def sigma_rates(self) -> np.ndarray:
        """Standard deviations of the rotational gusts (p, q, r), rad/s."""
        return np.array(self.scales.sigma_rates)

    @property
    def convection_speed(self) -> float:
        """V = max(airspeed, abs(mean_wind_ned)), m/s (with ``convection="airspeed"``, the initial
        V is max(airspeed, airspeed_floor): the generator's ``convection_speed``)."""
        return float(self.scales.convection_speed)

    @property
    def model_height(self) -> float:
        """The height the formulas use (the given height, at least ``min_model_height``), m."""
        return float(self.scales.model_height)

    def psd(self, f: ArrayLike) -> np.ndarray:
        """Analytic one-sided power spectral densities of (u, v, w) per Hz.

        The integral over f from 0 to infinity is ``sigma**2``; compare with
        ``scipy.signal.welch(x, fs=1/dt)``.

        Parameters
        ----------
        f : array_like
            Frequencies, Hz (>= 0), scalar or array.

        Returns
        -------
        numpy.ndarray
            Shape ``f.shape + (3,)``, (m/s)^2/Hz.
        """
        f = np.asarray(f, dtype=float)
        out = _core.dryden_psd(self.scales, f.ravel())
        return out.reshape(f.shape + (3,))

    def psd_rates(self, f: ArrayLike) -> np.ndarray:
        """Analytic one-sided PSDs of the rotational gusts (p, q, r) per Hz.

        Parameters
        ----------
        f : array_like
            Frequencies, Hz (>= 0), scalar or array.

        Returns
        -------
        numpy.ndarray
            Shape ``f.shape + (3,)``, (rad/s)^2/Hz.
        """
        f = np.asarray(f, dtype=float)
        out = _core.dryden_rate_psd(self.scales, f.ravel())
        return out.reshape(f.shape + (3,))

    # -- sampling ------------------------------------------------------------------------
    def generator(self, dt: float) -> _core.DrydenGenerator:
        """A C++ :class:`~snaphover.wind.DrydenGenerator` stepping by ``dt`` seconds (> 0; ``step()`` returns the
        NED gust)."""
        return _core.DrydenGenerator(self.params, float(dt))

    def sample(self, n: int, dt: float, frame: str = "wind", rates: bool = False) -> np.ndarray:
        """``n`` consecutive gust samples every ``dt`` seconds.

        Every call restarts from the seed, so the same object always gives the same series.
        The series is stationary from its first sample (the filter state starts in its
        stationary distribution).

        Parameters
        ----------
        n : int
            Number of samples, >= 0.
        dt : float
            Sample interval, s (> 0).
        frame : {"wind", "ned"}, default "wind"
            ``"wind"``: (u, v, w) in wind axes (those of :attr:`sigma` and :meth:`psd`);
            ``"ned"``: the same gusts in (north, east, down).
        rates : bool, default False
            Append the rotational gusts (p, q, r), rad/s; the velocity columns are the same
            as without them.

        Returns
        -------
        numpy.ndarray
            (n, 3) in m/s, or (n, 6) with ``rates``.

        Raises
        ------
        ValueError
            For a bad ``frame``, ``n`` or ``dt``.
        """
        if frame not in ("wind", "ned"):
            raise ValueError(f"frame must be 'wind' or 'ned', got {frame!r}")
        n = _checks.count("n", n)
        return self.generator(dt).sample(n, frame == "ned", bool(rates))


def _dryden_from_fields(items: Tuple[Tuple[str, Any], ...]) -> Dryden:
    """Module-level constructor for pickling."""
    return Dryden(**dict(items))


class Vibration:
    """Once-per-rev rotor vibration of the camera pose (:ref:`model-vibration`).

    A rotating imbalance: body x and y accelerations of amplitude ``horizontal_accel`` in
    quadrature (a vector of constant magnitude turning with the rotor, counter-clockwise seen
    from above), body z of amplitude ``vertical_accel``, all at ``frequency_hz``:
    ``a = (A_h cos(wt + phi_h), -A_h sin(wt + phi_h), A_v cos(wt + phi_v))``, offset ``-a / w^2``,
    so the displacement amplitude is ``A / (2 pi f)^2``. Applied only to the pose the camera is
    rendered from, never to the dynamics.

    ``frequency_hz=None`` (or 0) means the rotor frequency: ``rotor_speed / (2 pi)`` where the
    closed loop passes its trimmed rotor speed; standalone, the default vehicle's hover trim
    :func:`~snaphover.wind.hover_rotor_speed` (~301.6 rad/s, 48.0 Hz) is used. Immutable.

    Parameters
    ----------
    horizontal_accel : float, default 2 g
        Amplitude on body x and on body y, m/s^2 (>= 0).
    vertical_accel : float, default 3 g
        Amplitude on body z, m/s^2 (>= 0).
    frequency_hz : float, optional
        Frequency, Hz (> 0); None or 0: the rotor frequency.
    horizontal_phase, vertical_phase : float, default 0
        Phases, rad.

    Raises
    ------
    ValueError
        For a bad value, naming the field.

    Examples
    --------
    >>> import snaphover as sh
    >>> v = sh.Vibration()
    >>> round(v.frequency(), 1)                 # Hz, at the hover rotor speed
    48.0
    >>> v.offset([0.0, 0.001]).shape            # m, body axes
    (2, 3)
    """

    __slots__ = ("_params",)
    _params: _core.VibrationParams

    def __init__(
        self,
        horizontal_accel: float = _VIBRATION.horizontal_accel,
        vertical_accel: float = _VIBRATION.vertical_accel,
        frequency_hz: Optional[float] = None,
        horizontal_phase: float = _VIBRATION.horizontal_phase,
        vertical_phase: float = _VIBRATION.vertical_phase,
    ) -> None:
        p = _core.VibrationParams()
        p.horizontal_accel = _checks.number("horizontal_accel", horizontal_accel)
        p.vertical_accel = _checks.number("vertical_accel", vertical_accel)
        p.frequency_hz = 0.0 if frequency_hz is None else _checks.number("frequency_hz", frequency_hz)
        p.horizontal_phase = _checks.number("horizontal_phase", horizontal_phase)
        p.vertical_phase = _checks.number("vertical_phase", vertical_phase)
        p.validate()  # ValueError naming the field
        object.__setattr__(self, "_params", p)

    @property
    def horizontal_accel(self) -> float:
        """Amplitude on body x and y, m/s^2."""
        return float(self._params.horizontal_accel)

    @property
    def vertical_accel(self) -> float:
        """Amplitude on body z, m/s^2."""
        return float(self._params.vertical_accel)

    @property
    def frequency_hz(self) -> Optional[float]:
        """The given frequency, Hz, or None for the rotor frequency."""
        f = float(self._params.frequency_hz)
        return None if f == 0.0 else f

    @property
    def horizontal_phase(self) -> float:
        """Phase of the horizontal vibration, rad."""
        return float(self._params.horizontal_phase)

    @property
    def vertical_phase(self) -> float:
        """Phase of the vertical vibration, rad."""
        return float(self._params.vertical_phase)

    def _fields(self) -> Dict[str, Any]:
        return {name: getattr(self, name) for name in VIBRATION_FIELDS}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Vibration):
            return NotImplemented
        return self._fields() == other._fields()

    def __hash__(self) -> int:
        return hash(tuple(self._fields().items()))

    def __repr__(self) -> str:
        return "Vibration(" + ", ".join(f"{k}={v!r}" for k, v in self._fields().items()) + ")"

    def __reduce__(self) -> Tuple[Any, ...]:
        return (_vibration_from_fields, (tuple(self._fields().items()),))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Vibration is immutable: make a new one")

    @property
    def params(self) -> _core.VibrationParams:
        """The C++ :class:`~snaphover.wind.VibrationParams` (a fresh copy; frequency_hz = 0 for "the
        rotor frequency")."""
        p = _core.VibrationParams()
        for name in VIBRATION_FIELDS:
            setattr(p, name, getattr(self._params, name))
        return p

    def model(self, rotor_speed: Optional[float] = None) -> _core.VibrationModel:
        """The C++ :class:`~snaphover.wind.VibrationModel` at ``rotor_speed`` (rad/s, > 0; default
        :func:`~snaphover.wind.hover_rotor_speed`)."""
        speed = hover_rotor_speed() if rotor_speed is None else float(rotor_speed)
        return _core.VibrationModel(self.params, speed)

    def frequency(self, rotor_speed: Optional[float] = None) -> float:
        """The vibration frequency in Hz: the given one, or ``rotor_speed / (2 pi)`` (rad/s;
        default :func:`~snaphover.wind.hover_rotor_speed`)."""
        return self.model(rotor_speed).frequency_hz

    def amplitude(self, rotor_speed: Optional[float] = None) -> np.ndarray:
        """Displacement amplitudes (x, y, z) in body axes, m: A / (2 pi f)^2."""
        return np.array(self.model(rotor_speed).amplitude)

    def offset(self, t: ArrayLike, rotor_speed: Optional[float] = None) -> np.ndarray:
        """Camera position offset in body axes.

        Parameters
        ----------
        t : array_like
            Times, s (finite).
        rotor_speed : float, optional
            rad/s (default :func:`~snaphover.wind.hover_rotor_speed`).

        Returns
        -------
        numpy.ndarray
            Shape ``t.shape + (3,)``, m.

        Raises
        ------
        ValueError
            For times that are not finite.
        """
        return self._evaluate("offset_body", t, rotor_speed)

    def acceleration(self, t: ArrayLike, rotor_speed: Optional[float] = None) -> np.ndarray:
        """The offset's second time derivative, body axes: shape ``t.shape + (3,)``, m/s^2 (as
        :meth:`offset` for the arguments)."""
        return self._evaluate("acceleration_body", t, rotor_speed)

    def _evaluate(self, method: str, t: ArrayLike, rotor_speed: Optional[float]) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(t)):
            raise ValueError("t must be finite")
        out: np.ndarray = getattr(self.model(rotor_speed), method)(t.ravel())
        return out.reshape(t.shape + (3,))


def _vibration_from_fields(items: Tuple[Tuple[str, Any], ...]) -> Vibration:
    """Module-level constructor for pickling."""
    return Vibration(**dict(items))

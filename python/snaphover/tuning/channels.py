"""The tuned channels: which PIDs each tunes, the starting gains, and the search bounds."""
from __future__ import annotations

from typing import Dict, Tuple

#: cascaded channel -> (inner PID name, outer PID name, sign of the attitude command per unit
#: outer output)
CHANNELS: Dict[str, Tuple[str, str, float]] = {
    "lateral": ("roll", "y", +1.0),  # +right error -> roll right
    "longitudinal": ("pitch", "x", -1.0),  # +forward error -> nose down
}
_CASCADES = tuple(CHANNELS)
#: single-loop channels -> their PID (the inner_* gains; no outer loop)
SINGLE_CHANNELS: Dict[str, str] = {"height": "height", "yaw": "yaw"}
#: every tunable channel: the cascades, then the single loops
ALL_CHANNELS = _CASCADES + tuple(SINGLE_CHANNELS)
# Sign of the servo command per unit PID output (cascaded.hpp: tail = trim - PID_yaw).
_INNER_SIGN = {"lateral": 1.0, "longitudinal": 1.0, "height": 1.0, "yaw": -1.0}

#: the order of a channel's gains in a gain vector (the inner PID's, then the outer one's)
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
#: I_r Omega' (:ref:`model-drivetrain`), so a stiffer height loop swings the heading more.
BOUND_REASONS: Dict[str, str] = {
    "inner_ki": "integral floor: a reference step's ITAE drives integral gains to zero; the floor keeps "
                "integral action for trim errors and a steady wind",
    "outer_ki": "integral floor: a reference step's ITAE drives integral gains to zero; the floor keeps "
                "integral action for trim errors and a steady wind",
    "height.inner_kp": "height kp cap (150 (rad/s)/m): a stiffer height loop swings the heading more "
                       "(rotor torque and the drivetrain's spin-up reaction); see DEFAULT_BOUNDS",
}


def gain_names(channel: str) -> Tuple[str, ...]:
    """The tuned gains of a channel, in order.

    Parameters
    ----------
    channel : {"lateral", "longitudinal", "height", "yaw"}

    Returns
    -------
    tuple of str
        Six for the cascades (inner then outer kp, ki, kd), three otherwise.

    Raises
    ------
    ValueError
        For an unknown channel.
    """
    return GAIN_ORDER if _check_channel(channel) in _CASCADES else GAIN_ORDER[:3]


def pid_names(channel: str) -> Tuple[str, ...]:
    """The ControllerConfig PIDs a channel tunes.

    Parameters
    ----------
    channel : {"lateral", "longitudinal", "height", "yaw"}

    Returns
    -------
    tuple of str
        (inner, outer), e.g. ("roll", "y"), or (single,).

    Raises
    ------
    ValueError
        For an unknown channel.
    """
    if _check_channel(channel) in _CASCADES:
        return CHANNELS[channel][:2]
    return (SINGLE_CHANNELS[channel],)


def _check_channel(channel: str) -> str:
    if channel not in ALL_CHANNELS:
        raise ValueError(f"channel must be one of {ALL_CHANNELS}, got {channel!r}")
    return channel



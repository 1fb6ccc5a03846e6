"""The linear plant of each channel: the model's own linearisation about the hover trim (or,
asked for explicitly, the paper's eq 7/8). A linearisation that cannot be made raises; it never
falls back to the paper's matrices silently."""
from __future__ import annotations

import functools
from typing import TYPE_CHECKING, Optional, Tuple

import numpy as np

from .._core import HelicopterParams  # the C++ type (the model module is imported where used)
from .channels import _CASCADES, SINGLE_CHANNELS, _check_channel

if TYPE_CHECKING:
    from ..model import Linearization


def channel_model(channel: str, source: str = "model",
                  params: Optional[HelicopterParams] = None) -> Tuple[np.ndarray, np.ndarray, str]:
    """The channel's linear hover model.

    Parameters
    ----------
    channel : {"lateral", "longitudinal", "height", "yaw"}
    source : {"model", "paper", "auto"}, default "model"
        ``"model"`` takes it from the nonlinear model's own linearisation about the hover trim
        (``snaphover.Helicopter().linearize(trim)``); ``"paper"`` uses paper eq 7/8
        (:func:`snaphover.model.paper_models`; the cascades only). ``"auto"`` is the same as
        ``"model"`` (kept for old scripts): a linearisation that fails raises, it never falls
        back to the paper's matrices.
    params : snaphover.HelicopterParams, optional
        The vehicle (default: the default one), linearised about its own hover trim at the
        default height.

    Returns
    -------
    tuple
        ``(A, B, source_used)``: the (n, n) and (n,) matrices of the channel's states
        ([velocity, rate, angle, flapping] for the cascades, [w, rotor_speed] or [r,
        tail_thrust(, rotor_speed)] otherwise) and ``"model"`` or ``"paper"``.

    Raises
    ------
    ValueError
        For an unknown channel or source, or the paper's model of a single channel.
    RuntimeError
        If the vehicle has no hover trim.
    """
    _check_channel(channel)
    if source not in ("auto", "model", "paper"):
        raise ValueError(f"source must be 'model', 'paper' or 'auto' (= 'model'), got {source!r}")
    if source == "paper":
        if channel in SINGLE_CHANNELS:
            raise ValueError(f"the paper gives no linear model for the {channel} channel; use source='model'")
        from ..model import paper_models

        block = paper_models()[channel]
        return np.array(block.A, dtype=float), np.array(block.B, dtype=float).reshape(4), "paper"
    if params is not None and source == "paper":
        raise ValueError("params applies to source='model' only (the paper's matrices are one vehicle's)")
    a, b = _linearized_channel(channel, params)
    return a, b, "model"


@functools.lru_cache(maxsize=1)
def _hover_linearization() -> Linearization:
    from ..model import Helicopter

    heli = Helicopter()
    return heli.linearize(heli.trim_hover())


def _linearization_of(params: Optional[HelicopterParams]) -> Linearization:
    if params is None:
        return _hover_linearization()
    from ..model import Helicopter

    heli = Helicopter(params)
    return heli.linearize(heli.trim_hover())


_SINGLE_BLOCKS = {"height": (("w", "rotor_speed"), "rotor_speed"), "yaw": (("r", "tail_thrust"), "tail_thrust")}
#: The blocks for the dc_motor drivetrain (docs/model.md § Drivetrain), whose fuselage feels the motor's reaction:
#: the yaw block keeps the rotor speed, which the yaw rate moves (the shaft balance
#: I_r (Omega' - r') = Q_m - Q_mr) and which moves the motor torque on the fuselage; the height
#: block's rotor speed is the shaft's own response with the fuselage held in heading by the yaw
#: loop (row Omega minus row r of the Jacobians).
_SINGLE_BLOCKS_DC = {"height": (("w", "rotor_speed"), "rotor_speed"),
                     "yaw": (("r", "tail_thrust", "rotor_speed"), "tail_thrust")}


def _linearized_channel(channel: str, params: Optional[HelicopterParams] = None) -> Tuple[np.ndarray, np.ndarray]:
    lin = _linearization_of(params)
    if channel in _CASCADES:
        block = lin.lateral if channel == "lateral" else lin.longitudinal
        return np.array(block.A, dtype=float), np.array(block.B, dtype=float).reshape(4)
    full_a, full_b = np.array(lin.A, dtype=float), np.array(lin.B, dtype=float)
    dc_motor = (_hover_drivetrain() if params is None else str(params.drivetrain)) == "dc_motor"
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
    from ..model import HelicopterParams

    return HelicopterParams().drivetrain



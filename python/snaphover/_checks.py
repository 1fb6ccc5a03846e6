"""Argument checks shared by the Python wrappers and the settings: a bad value raises
ValueError naming it. (Ranges that belong to a quantity are checked in C++, where it lives.)"""
from __future__ import annotations

import numbers
from typing import Any

import numpy as np

#: The C++ settings are 32-bit ints; their own, narrower ranges are checked in C++.
_INT_MIN, _INT_MAX = -2**31, 2**31 - 1


def integer(name: str, value: Any) -> int:
    """``value`` as a C++ int setting (a count, a size in px): an integer, not a bool and not a
    float (2.5 frames is a mistake, not 2; 2.0 is refused too, as a sign of one)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if not _INT_MIN <= value <= _INT_MAX:
        raise ValueError(f"{name} must be an integer of at most 31 bits, got {value}")
    return value


def number(name: str, value: Any) -> float:
    """``value`` as a real setting: an int or a float, not a bool (``duration=True`` is a
    mistake, not 1 s). NaN and inf pass through to the C++ range checks."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        return float(value)
    except OverflowError:
        raise ValueError(f"{name} must be a finite number, got an integer of {int(value).bit_length()} bits") from None

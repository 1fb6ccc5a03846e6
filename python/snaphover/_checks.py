"""Argument checks shared by the Python wrappers: a bad value raises ValueError naming it."""
from __future__ import annotations

import math
import numbers
from typing import Any

#: The C++ settings are 32-bit ints; their own, narrower ranges are checked in C++.
_INT_MIN, _INT_MAX = -2**31, 2**31 - 1


def integer(name: str, value: Any) -> int:
    """``value`` as a C++ int setting: an integer (or an integral float), not a bool."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, numbers.Real)):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if not isinstance(value, numbers.Integral):
        if not (math.isfinite(value) and float(value).is_integer()):
            raise ValueError(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if not _INT_MIN <= value <= _INT_MAX:
        raise ValueError(f"{name} must be an integer of at most 31 bits, got {value}")
    return value


def number(name: str, value: Any) -> float:
    """``value`` as a float setting (NaN and inf pass through to the C++ range checks)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {value!r}")
    return float(value)

"""Argument checks shared by the Python wrappers and the settings: a bad value raises
ValueError naming it. (Ranges that belong to a quantity are checked in C++, where it lives.)"""
from __future__ import annotations

import numbers
from typing import Any, SupportsInt, cast

import numpy as np


def integer(name: str, value: Any, bits: int = 31) -> int:
    """``value`` as a C++ integer setting (a count, a size in px): an integer, not a bool and not
    a float (2.5 frames is a mistake, not 2; 2.0 is refused too, as a sign of one), that fits a
    signed integer of ``bits`` bits and a sign (31: a C++ int, the type of most settings; 63: a
    std::int64_t). Narrower ranges that belong to a quantity are checked in C++."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    result = int(value)
    if not -2**bits <= result <= 2**bits - 1:
        raise ValueError(f"{name} must be an integer of at most {bits} bits, got {result}")
    return result


#: Seeds are unsigned 64-bit integers: 0 <= seed <= MAX_SEED.
MAX_SEED = 2**64 - 1


def seed(value: Any) -> int:
    """Check a seed: an integer in [0, 2**64), the unsigned 64-bit seed of the C++ generators.

    Parameters
    ----------
    value : int or str
        The seed: an integer (not a bool, not a float: 2.0 is refused), or a string of digits
        (a command line's), which counts as its integer.

    Returns
    -------
    int
        The seed.

    Raises
    ------
    ValueError
        If ``value`` is not such an integer or lies outside [0, 2**64).

    Examples
    --------
    >>> from snaphover.settings import check_seed
    >>> check_seed(7), check_seed("42")
    (7, 42)
    >>> check_seed(-1)
    Traceback (most recent call last):
    ...
    ValueError: seed must be in [0, 2**64), got -1
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        text = value.strip() if isinstance(value, str) else ""
        if text.lstrip("+-").isdigit():  # a command line's "-1" is the integer -1 (out of range)
            value = int(text)
        else:
            raise ValueError(f"seed must be an integer in [0, 2**64), got {value!r}")
    result = int(value)
    if not 0 <= result <= MAX_SEED:
        raise ValueError(f"seed must be in [0, 2**64), got {result}")
    return result


def count(name: str, value: Any) -> int:
    """``value`` as a number of steps or samples: a non-negative integer (not a bool, not 2.0)
    of at most 63 bits, the C++ int64 it becomes."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be a non-negative integer, got {value!r}")
    result = int(value)
    if result < 0:
        raise ValueError(f"{name} must be non-negative, got {result}")
    if result > 2**63 - 1:
        raise ValueError(f"{name} must be an integer of at most 63 bits, got {result}")
    return result


def number(name: str, value: Any) -> float:
    """``value`` as a real setting: an int or a float, not a bool (``duration=True`` is a
    mistake, not 1 s). NaN and inf pass through to the C++ range checks."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        return float(value)
    except OverflowError:
        # Only an integer (or a ratio of them) overflows a float: it converts with int().
        bits = int(cast(SupportsInt, value)).bit_length()
        raise ValueError(f"{name} must be a finite number, got an integer of {bits} bits") from None

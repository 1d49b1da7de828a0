"""Keyword checks shared by the environments, their tasks and terrain, and the body tables.

Each names the keyword, the allowed values and what was given; numpy scalars are numbers like
Python's (``np.float32(0.5)``, ``np.int64(3)``), booleans are not numbers.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping

import numpy as np


def is_real(value) -> bool:
    """A real number (Python or numpy), not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def checked_number(name: str, value, low: float, high: float) -> float:
    """One finite number inside [low, high] (a keyword that takes no range)."""
    if isinstance(value, (tuple, list, np.ndarray)):
        raise TypeError(f"{name} takes one number in [{low}, {high}], not a range; got {value!r}")
    if not is_real(value):
        raise TypeError(f"{name} must be a number in [{low}, {high}], got {value!r}")
    if not (math.isfinite(value) and low <= value <= high):
        raise ValueError(f"{name} must lie in [{low}, {high}], got {value!r}")
    return float(value)


def checked_range(name: str, value, low: float, high: float) -> tuple[float, float]:
    """A number or a (low, high) pair (drawn at every reset) inside [low, high]."""
    pair = tuple(value) if isinstance(value, (tuple, list, np.ndarray)) else (value, value)
    if len(pair) != 2 or not all(is_real(v) for v in pair):
        raise TypeError(f"{name} must be a number or a (low, high) pair in [{low}, {high}], got {value!r}")
    if not all(math.isfinite(v) and low <= v <= high for v in pair) or pair[0] > pair[1]:
        raise ValueError(f"{name} must lie in [{low}, {high}] (a range as low <= high), got {value!r}")
    return float(pair[0]), float(pair[1])


def checked_integer(name: str, value, low: int, high: int) -> int:
    """An integer (Python or numpy) inside [low, high]."""
    if not isinstance(value, numbers.Integral) or isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be an integer in [{low}, {high}], got {value!r}")
    if not low <= value <= high:
        raise ValueError(f"{name} must be an integer in [{low}, {high}], got {value!r}")
    return int(value)


def checked_bool(name: str, value) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def checked_choice(name: str, value, choices) -> str:
    if not isinstance(value, str) or value not in choices:
        raise ValueError(f"{name} must be one of {list(choices)}, got {value!r}")
    return value


def checked_mapping(name: str, value, known, low: float, high: float, what: str = "name") -> dict[str, float]:
    """A mapping of known names (of ``what``: links, terms) to finite numbers inside [low, high] (``None``: empty)."""
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise TypeError(f"{name} must be a mapping of names to numbers (e.g. {{{sorted(known)[0]!r}: 1.0}}), "
                        f"got {type(value).__name__} {value!r}")
    unknown = sorted(repr(k) for k in value if k not in known)
    if unknown:
        raise ValueError(f"{name}: there is no {what} {', '.join(unknown)}; the {what}s are {sorted(known)}")
    return {key: checked_number(f"{name}[{key!r}]", v, low, high) for key, v in value.items()}

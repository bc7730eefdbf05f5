"""Input validation shared by every public entry point.

Every check raises :class:`InputError` (a :class:`ValueError`) with one line that names
the parameter and the rule it broke, e.g. ``"pelvis_height must be positive (got -1.0)"``.
The command-line interface turns these into ``lipsl: error: ...`` and exit status 2.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

__all__ = [
    "InputError",
    "UnknownArgument",
    "as_float_array",
    "check_choice",
    "check_finite",
    "check_nonnegative",
    "check_positive",
    "check_scalar",
    "finite",
    "nonnegative",
    "positive",
    "scalar_or_array",
]


class InputError(ValueError):
    """Invalid user input; the message names the parameter and the rule."""


class UnknownArgument(InputError, TypeError):
    """An unknown keyword argument: a ValueError (as all bad input) and a TypeError (as Python)."""


def _fmt(value: Any) -> str:
    arr = np.asarray(value)
    if arr.ndim == 0:
        return repr(arr.item())
    return f"array of shape {arr.shape}"


def as_float_array(name: str, value: Any) -> np.ndarray:
    """Convert ``value`` to a float array, refusing non-numeric input.

    Parameters
    ----------
    name : str
        Parameter name used in the error message.
    value : array_like
        Number or array of numbers.

    Returns
    -------
    numpy.ndarray
        Float64 array (0-d for scalars).
    """
    if type(value) is float:
        return np.asarray(value, dtype=float)
    if type(value) is int:
        try:
            return np.asarray(float(value))
        except OverflowError:
            raise InputError(f"{name} must be a finite number (got an integer beyond the "
                             "float range)") from None  # fmt: skip
    if isinstance(value, bool) or value is None or isinstance(value, str | bytes):
        raise InputError(f"{name} must be a number (got {value!r})")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raw = np.asarray(None)
    if raw.dtype.kind not in "iuf":  # strings, booleans, objects, complex: not numbers
        raise InputError(f"{name} must be a number or an array of numbers (got {value!r})")
    return raw.astype(float, copy=False)


def check_finite(name: str, value: Any) -> np.ndarray:
    """Return ``value`` as a float array after checking it holds no NaN or infinity."""
    arr = as_float_array(name, value)
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)] if arr.ndim else arr
        raise InputError(f"{name} must be finite (got {_fmt(np.asarray(bad).ravel()[0])})")
    return arr


def check_positive(name: str, value: Any) -> np.ndarray:
    """Return ``value`` after checking it is finite and strictly positive."""
    arr = check_finite(name, value)
    if np.any(arr <= 0):
        bad = arr[arr <= 0] if arr.ndim else arr
        raise InputError(f"{name} must be positive (got {_fmt(np.asarray(bad).ravel()[0])})")
    return arr


def check_nonnegative(name: str, value: Any) -> np.ndarray:
    """Return ``value`` after checking it is finite and not negative."""
    arr = check_finite(name, value)
    if np.any(arr < 0):
        bad = arr[arr < 0] if arr.ndim else arr
        raise InputError(f"{name} must not be negative (got {_fmt(np.asarray(bad).ravel()[0])})")
    return arr


def check_scalar(
    name: str, value: Any, check: Callable[[str, Any], np.ndarray] = check_positive
) -> float:
    """``check(name, value)`` (default :func:`check_positive`) of one number, as a float.

    An array (any shape but 0-d) is refused with ``"<name> must be a scalar (got shape ...)"``.
    """
    arr = check(name, value)
    if arr.ndim:
        raise InputError(f"{name} must be a scalar (got shape {arr.shape})")
    return float(arr)


def check_choice(name: str, value: Any, choices: Iterable[str]) -> str:
    """Return ``value`` after checking it is one of ``choices``."""
    options = tuple(choices)
    if not isinstance(value, str) or value not in options:
        listed = ", ".join(repr(c) for c in options)
        raise InputError(f"{name} must be one of {listed} (got {value!r})")
    return value


def scalar_or_array(arr: np.ndarray) -> float | np.ndarray:
    """Return a Python float for 0-d arrays, else the array itself."""
    if np.ndim(arr) == 0:
        return float(arr)
    return arr


def _scalar(arr: np.ndarray) -> float | np.ndarray:
    return float(arr) if arr.ndim == 0 else arr


def finite(name: str, value: Any) -> float | np.ndarray:
    """:func:`check_finite`, returning a Python float for a scalar (fast for floats)."""
    if type(value) is float and value - value == 0.0:
        return value
    return _scalar(check_finite(name, value))


def positive(name: str, value: Any) -> float | np.ndarray:
    """:func:`check_positive`, returning a Python float for a scalar (fast for floats)."""
    if type(value) is float and value - value == 0.0 and value > 0.0:
        return value
    return _scalar(check_positive(name, value))


def nonnegative(name: str, value: Any) -> float | np.ndarray:
    """:func:`check_nonnegative`, returning a Python float for a scalar (fast for floats)."""
    if type(value) is float and value - value == 0.0 and value >= 0.0:
        return value
    return _scalar(check_nonnegative(name, value))

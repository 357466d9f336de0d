"""Input checks shared by the maths modules.

Every failure is a ``ValueError`` whose message says what was expected and what
was given, so that a student who passes a wrong γ or a ragged table learns what
to fix from the message alone.
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = ["check_gamma", "check_epsilon", "check_horizon", "check_count",
           "check_probability", "as_float_array"]


def _is_real_scalar(value) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, (numbers.Real, np.floating, np.integer)):
        return True
    # a 0-d numpy array of numbers, e.g. the result of np.clip(0.9, 0, 1)
    return isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu"


def check_probability(value, name: str) -> float:
    """Return ``value`` as a float in [0, 1], or raise ``ValueError``.

    Examples
    --------
    >>> check_probability(0.25, "p")
    0.25
    >>> check_probability(1.5, "p")
    Traceback (most recent call last):
    ...
    ValueError: p must be in [0, 1]; got 1.5
    """
    if not _is_real_scalar(value):
        raise ValueError(
            f"{name} must be a real number in [0, 1]; got {value!r} ({type(value).__name__})")
    number = float(value)
    if not (0.0 <= number <= 1.0):  # also rejects NaN
        raise ValueError(f"{name} must be in [0, 1]; got {_shown(value)!r}")
    return number


def _shown(value):
    """The value as the user would write it: 1.5, not np.float64(1.5)."""
    return value.item() if isinstance(value, (np.generic, np.ndarray)) else value


def check_gamma(gamma) -> float:
    """Return the discount γ as a float in [0, 1], or raise ``ValueError``.

    Examples
    --------
    >>> check_gamma(0.9)
    0.9
    >>> check_gamma(-0.1)
    Traceback (most recent call last):
    ...
    ValueError: gamma (the discount) must be in [0, 1]; got -0.1
    """
    return check_probability(gamma, "gamma (the discount)")


def check_epsilon(epsilon) -> float:
    """Return the per-step error rate ε as a float in [0, 1], or raise ``ValueError``.

    Examples
    --------
    >>> check_epsilon(0.02)
    0.02
    """
    return check_probability(epsilon, "epsilon (the per-step error rate)")


def check_horizon(horizon, name: str = "horizon") -> int:
    """Return ``horizon`` as a positive ``int``, or raise ``ValueError``.

    Integers ≥ 1 pass, and so do floats with an integer value (``200.0``, as a
    float slider or ``np.linspace`` produces). Booleans, strings, fractions
    and numbers below 1 are refused.

    Examples
    --------
    >>> check_horizon(200), check_horizon(50.0)
    (200, 50)
    >>> check_horizon(2.5)
    Traceback (most recent call last):
    ...
    ValueError: horizon must be a positive integer; got 2.5 (float)
    """
    if isinstance(horizon, (bool, np.bool_)) or not isinstance(horizon, (numbers.Integral, np.integer)):
        if (isinstance(horizon, (float, np.floating)) and np.isfinite(horizon)
                and float(horizon).is_integer() and horizon >= 1):
            return int(horizon)
        raise ValueError(f"{name} must be a positive integer; got {horizon!r} ({type(horizon).__name__})")
    if horizon < 1:
        raise ValueError(f"{name} must be a positive integer (>= 1); got {_shown(horizon)!r}")
    return int(horizon)


def check_count(count, name: str) -> int:
    """Return ``count`` as a non-negative ``int`` (0 allowed), or raise ``ValueError``.

    Examples
    --------
    >>> check_count(0, "n_sweeps"), check_count(3.0, "n_sweeps")
    (0, 3)
    >>> check_count(-1, "n_sweeps")
    Traceback (most recent call last):
    ...
    ValueError: n_sweeps must be a non-negative integer; got -1 (int)
    """
    if _is_real_scalar(count) and not isinstance(count, np.ndarray) and float(count) == 0.0:
        return 0
    try:
        return check_horizon(count, name)
    except ValueError:
        raise ValueError(
            f"{name} must be a non-negative integer; got {count!r} ({type(count).__name__})") from None


def as_float_array(value, name: str, expected: str) -> np.ndarray:
    """Convert ``value`` to a float array, turning NumPy's conversion errors into a clear ``ValueError``.

    Examples
    --------
    >>> as_float_array([[1, 2], [3, 4]], "R", "shape (S, A)").shape
    (2, 2)
    >>> as_float_array([[1, 2], [3]], "R", "shape (S, A)")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: R must be an array of numbers with shape (S, A); got a list that NumPy cannot turn into one (...)
    """
    try:
        return np.array(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise ValueError(
            f"{name} must be an array of numbers with {expected}; got a {type(value).__name__} "
            f"that NumPy cannot turn into one ({err})") from None


def lane_states(states) -> np.ndarray:
    """``states`` as a float array of shape (N, 2), columns (offset, heading), or ``ValueError``.

    Examples
    --------
    >>> lane_states([0.1, 0.0])
    array([[0.1, 0. ]])
    """
    S = np.atleast_2d(np.asarray(states, dtype=float))
    if S.ndim != 2 or S.shape[-1] != 2:
        raise ValueError(f"lane states must have shape (N, 2) with columns (offset, heading); got shape {S.shape}")
    return S

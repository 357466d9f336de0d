"""Input checks shared by the maths modules. Every failure is a ``ValueError``
whose message says what was expected and what was given."""

from __future__ import annotations

import numbers

import numpy as np

__all__ = ["check_gamma", "check_epsilon", "check_horizon", "check_probability"]


def check_probability(value, name: str) -> float:
    """Return ``value`` as a float in [0, 1], or raise ``ValueError``."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise ValueError(f"{name} must be a real number in [0, 1]; got {value!r} ({type(value).__name__})")
    value = float(value)
    if not (0.0 <= value <= 1.0):  # also rejects NaN
        raise ValueError(f"{name} must be in [0, 1]; got {value!r}")
    return value


def check_gamma(gamma) -> float:
    """Return the discount as a float in [0, 1], or raise ``ValueError``."""
    return check_probability(gamma, "gamma (the discount)")


def check_epsilon(epsilon) -> float:
    """Return the per-step error rate as a float in [0, 1], or raise ``ValueError``."""
    return check_probability(epsilon, "epsilon (the per-step error rate)")


def check_horizon(horizon, name: str = "horizon") -> int:
    """Return ``horizon`` as a positive ``int``, or raise ``ValueError``."""
    if isinstance(horizon, bool) or not isinstance(horizon, (numbers.Integral, np.integer)):
        if isinstance(horizon, (float, np.floating)) and float(horizon).is_integer() and horizon >= 1:
            return int(horizon)
        raise ValueError(f"{name} must be a positive integer; got {horizon!r} ({type(horizon).__name__})")
    if horizon < 1:
        raise ValueError(f"{name} must be a positive integer (>= 1); got {horizon!r}")
    return int(horizon)

"""The compounding-error model of behavior cloning ("imitation learning is cliff walking").

One fixed model: an episode has steps t = 1..H. At each step a policy that is
still on the expert's state distribution slips off it with probability ε. Once
off, it stays off, and every step spent off costs 1. The expected cost is

    J(ε, H) = Σ_{t=1}^{H} (1 − (1 − ε)^t),

which grows like ε·H²/2 while εH ≪ 1 and bends back to slope 1 (J ≈ H − 1/ε)
once εH ≫ 1, since the cost can never exceed H. Ross & Bagnell (2010),
Theorem 2.1, bound the behavior-cloning cost by ε·H²; naive supervised
reasoning would predict only ε·H.
"""

from __future__ import annotations

import numpy as np

from ._validate import check_epsilon, check_horizon

__all__ = ["expected_cliff_cost", "simulate_cliff_cost", "naive_cost", "bc_bound"]


def _horizons(horizon):
    """Validated horizon(s) as float, and whether a scalar was given.

    Arrays of numbers are checked in one vectorized pass (a widget may pass a
    few hundred horizons per slider move); the first bad entry is then handed
    to :func:`check_horizon` for its message.
    """
    arr = np.asarray(horizon)
    if arr.ndim == 0:
        return float(check_horizon(horizon)), True
    if arr.dtype.kind in "iu":
        bad = arr < 1
    elif arr.dtype.kind == "f":
        with np.errstate(invalid="ignore"):
            bad = ~np.isfinite(arr) | (arr < 1) | (arr != np.round(arr))
    else:  # bools, strings, objects: element by element, for the message
        return np.array([check_horizon(h) for h in arr.ravel().tolist()], dtype=float).reshape(arr.shape), False
    if bad.any():
        check_horizon(arr[bad].ravel()[0].item())  # raises, naming the first bad entry
    return arr.astype(float), False


def _epsilons(epsilon):
    """Validated ε value(s) as float, and whether a scalar was given (vectorized like ``_horizons``)."""
    arr = np.asarray(epsilon)
    if arr.ndim == 0:
        return check_epsilon(epsilon), True
    if arr.dtype.kind not in "fiu":
        return np.array([check_epsilon(e) for e in arr.ravel().tolist()], dtype=float).reshape(arr.shape), False
    with np.errstate(invalid="ignore"):
        bad = ~((arr >= 0) & (arr <= 1))   # NaN fails both comparisons
    if bad.any():
        check_epsilon(arr[bad].ravel()[0].item())
    return arr.astype(float), False


def _broadcast(epsilon, horizon):
    """Validated (ε, H) as broadcast float arrays, and whether both were scalars."""
    eps, eps_scalar = _epsilons(epsilon)
    H, h_scalar = _horizons(horizon)
    try:
        eps, H = np.broadcast_arrays(np.asarray(eps, dtype=float), np.asarray(H, dtype=float))
    except ValueError:
        raise ValueError(
            "epsilon and horizon must broadcast against each other; got shapes "
            f"{np.shape(eps)} and {np.shape(H)}") from None
    return eps, H, eps_scalar and h_scalar


#: Terms of the small-εH series in :func:`_cliff_cost`; with εH ≤ 1 the k-th term
#: is below H (εH)^k / (k+1)!, so 30 terms reach machine precision.
_SERIES_TERMS = 30


def _cliff_cost(eps: np.ndarray, H: np.ndarray) -> np.ndarray:
    """Σ_{t=1}^{H} (1 − (1−ε)^t) for broadcast float arrays, accurate to rounding.

    The closed form H − (1−ε)(1 − (1−ε)^H)/ε subtracts two numbers close to H
    when εH is small (it loses every digit at ε = 1e-9, H = 200). There the
    finite alternating series Σ_{k≥1} (−1)^{k+1} ε^k C(H+1, k+1) is used
    instead (it follows from Σ_{t=1}^{H} C(t, k) = C(H+1, k+1)); its terms
    shrink at least as fast as 1/(k+1)! when εH ≤ 1.
    """
    cost = np.empty(np.broadcast(eps, H).shape)
    small = eps * H <= 1.0
    if np.any(small):
        e, h = eps[small], H[small]
        term = e * h * (h + 1.0) / 2.0          # ε C(H+1, 2)
        total = term.copy()
        for k in range(1, _SERIES_TERMS):      # term_{k+1} = term_k · (−ε)(H−k)/(k+2)
            term = term * (-e) * (h - k) / (k + 2.0)
            total += term
        cost[small] = total
    big = ~small
    if np.any(big):
        e, h = eps[big], H[big]
        with np.errstate(divide="ignore"):      # log1p(-1) = -inf is fine: (1-ε)^H = 0
            stay_all = np.expm1(h * np.log1p(-e))  # (1−ε)^H − 1, without rounding 1−ε
        cost[big] = h + (1.0 - e) * stay_all / e
    return cost


def expected_cliff_cost(epsilon, horizon):
    """Exact expected cost Σ_{t=1}^{H} (1 − (1−ε)^t) = H − (1−ε)(1 − (1−ε)^H)/ε.

    Step t is off the expert's distribution unless none of the t coins so far
    has slipped, which has probability (1−ε)^t; summing P(off at t) over the
    steps gives the expectation. It grows like ε·H²/2 while εH ≪ 1 and like
    H − 1/ε once εH ≫ 1.

    Parameters
    ----------
    epsilon : float in [0, 1], or an array of them
    horizon : int >= 1, or an array of them
        ``epsilon`` and ``horizon`` broadcast against each other.

    Returns
    -------
    float, or ndarray if either argument is an array

    Raises
    ------
    ValueError
        If an ε lies outside [0, 1] or a horizon is not a positive integer.

    Examples
    --------
    >>> round(expected_cliff_cost(0.02, 50), 3)
    18.844
    >>> expected_cliff_cost(0.5, [1, 2])
    array([0.5 , 1.25])
    >>> expected_cliff_cost([0.0, 1.0], 10)
    array([ 0., 10.])
    """
    eps, H, scalar = _broadcast(epsilon, horizon)
    cost = _cliff_cost(eps, H)
    return float(cost) if scalar else cost


def simulate_cliff_cost(epsilon, horizon, n_episodes: int, rng=None):
    """Monte Carlo estimate of the cliff cost, vectorized over episodes.

    Each episode draws its first slip time T ~ Geometric(ε) on {1, 2, ...}
    (the first step at which an ε-coin comes up); the episode then spends the
    steps T..H off the expert's distribution, so its cost is max(0, H − T + 1).
    Drawing T directly is equivalent to flipping one ε-coin per step, and it
    costs one random number per episode instead of H.

    Parameters
    ----------
    epsilon : float in [0, 1]
        Per-step probability of slipping off the expert's distribution.
    horizon : int >= 1
        Steps per episode, H.
    n_episodes : int >= 1
    rng : numpy.random.Generator, optional
        Source of randomness; a fresh unseeded generator if omitted.

    Returns
    -------
    mean : float
        Average cost over ``n_episodes``.
    sem : float
        Its standard error, std / sqrt(n_episodes) (0 for a single episode).

    Examples
    --------
    >>> mean, sem = simulate_cliff_cost(0.02, 50, 20_000, rng=np.random.default_rng(0))
    >>> abs(mean - expected_cliff_cost(0.02, 50)) < 4 * sem
    True
    """
    epsilon = check_epsilon(epsilon)
    horizon = check_horizon(horizon)
    n_episodes = check_horizon(n_episodes, "n_episodes")
    rng = np.random.default_rng() if rng is None else rng
    if epsilon == 0.0:
        return 0.0, 0.0
    first_slip = rng.geometric(epsilon, size=n_episodes)
    cost = np.clip(horizon - first_slip + 1, 0, None).astype(float)
    sem = float(cost.std(ddof=1) / np.sqrt(n_episodes)) if n_episodes > 1 else 0.0
    return float(cost.mean()), sem


def naive_cost(epsilon, horizon):
    """The naive supervised-learning estimate ε·H: count only the mistakes themselves.

    It treats each step as an independent test example, as if a slip did not
    change the states that follow.

    Examples
    --------
    >>> naive_cost(0.02, 50)
    1.0
    >>> naive_cost(0.02, [50, 200])
    array([1., 4.])
    """
    eps, H, scalar = _broadcast(epsilon, horizon)
    cost = eps * H
    return float(cost) if scalar else cost


def bc_bound(epsilon, horizon):
    """The behavior-cloning bound ε·H² (Ross & Bagnell 2010, Theorem 2.1).

    A policy that errs with probability ε per step on the expert's states pays
    at most ε·H² more than the expert over H steps: quadratic, not linear, in H.

    Examples
    --------
    >>> bc_bound(0.02, 200) / bc_bound(0.02, 50)
    16.0
    >>> bc_bound([0.01, 0.02], 100)
    array([100., 200.])
    """
    eps, H, scalar = _broadcast(epsilon, horizon)
    cost = eps * H ** 2
    return float(cost) if scalar else cost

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
    arr = np.asarray(horizon)
    if arr.ndim == 0:
        return check_horizon(horizon), True
    flat = [check_horizon(h) for h in arr.ravel().tolist()]
    return np.array(flat, dtype=float).reshape(arr.shape), False


def expected_cliff_cost(epsilon, horizon):
    """Exact expected cost Σ_{t=1}^{H} (1 − (1−ε)^t) = H − (1−ε)(1 − (1−ε)^H)/ε.

    Parameters
    ----------
    epsilon : float in [0, 1]
    horizon : int >= 1, or an array of them

    Examples
    --------
    >>> round(expected_cliff_cost(0.02, 50), 3)
    18.844
    >>> expected_cliff_cost(0.5, [1, 2])
    array([0.5 , 1.25])
    """
    epsilon = check_epsilon(epsilon)
    H, scalar = _horizons(horizon)
    if epsilon == 0.0:
        cost = np.zeros_like(np.asarray(H, dtype=float))
    else:
        stay = 1.0 - epsilon
        cost = H - stay * (1.0 - stay ** np.asarray(H, dtype=float)) / epsilon
    return float(cost) if scalar else cost


def simulate_cliff_cost(epsilon, horizon, n_episodes: int, rng=None):
    """Monte Carlo estimate of the cliff cost, vectorized over episodes.

    Each episode draws its first slip time T ~ Geometric(ε) on {1, 2, ...}
    (the first step at which an ε-coin comes up); the episode then spends the
    steps T..H off the expert's distribution, so its cost is max(0, H − T + 1).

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

    Examples
    --------
    >>> naive_cost(0.02, 50)
    1.0
    """
    epsilon = check_epsilon(epsilon)
    H, scalar = _horizons(horizon)
    return float(epsilon * H) if scalar else epsilon * H


def bc_bound(epsilon, horizon):
    """The behavior-cloning bound ε·H² (Ross & Bagnell 2010, Theorem 2.1).

    Examples
    --------
    >>> bc_bound(0.02, 200) / bc_bound(0.02, 50)
    16.0
    """
    epsilon = check_epsilon(epsilon)
    H, scalar = _horizons(horizon)
    return float(epsilon * H ** 2) if scalar else epsilon * np.asarray(H) ** 2

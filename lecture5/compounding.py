"""The compounding-error model of behavior cloning ("imitation learning is cliff walking").

One fixed model: an episode has steps t = 1..H. At each step a policy that is
still on the expert's state distribution slips off it with probability ε. Once
off, it stays off, and every step spent off costs 1. The expected cost is

    J(ε, H) = Σ_{t=1}^{H} (1 − (1 − ε)^t),

which grows like ε·H²/2 while εH ≪ 1 and bends back to slope 1 (J ≈ H − 1/ε)
once εH ≫ 1, since the cost can never exceed H. Ross & Bagnell (2010),
Theorem 2.1, bound the behavior-cloning cost by ε·H²; naive supervised
reasoning would predict only ε·H.

Chapter 8's figure draws one :class:`CliffCurves` per ε:

- the Monte Carlo measurement at a few horizons (mean ± standard error),
- the exact expected cost J(ε, H) on a dense grid,
- the naive prediction ε·H and the bound ε·H²,
- the ceiling H (the cost can never exceed the number of steps).

Pure numpy: no matplotlib, no widgets.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import check_epsilon, check_horizon

__all__ = ["expected_cliff_cost", "simulate_cliff_cost", "naive_cost", "bc_bound", "union_bound",
           "CliffCurves", "MEASURED_HORIZONS", "cliff_curves", "measure_cliff_costs",
           "cliff_cost_std", "cost_ratio", "crossover_horizon"]

#: The horizons at which chapter 8 measures the cost: log-spaced from 5 to 2000 steps.
MEASURED_HORIZONS = (5, 10, 20, 35, 50, 75, 100, 150, 200, 300, 500, 1000, 2000)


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


def union_bound(epsilon, horizon):
    """The per-step bound 1 − (1−ε)^t ≤ ε·t summed over an episode: ε·H(H+1)/2.

    It lies between the exact cost :func:`expected_cliff_cost` and the bound
    :func:`bc_bound`, since H + 1 ≤ 2H for every H ≥ 1.

    Examples
    --------
    >>> union_bound(0.02, 50)
    25.5
    >>> expected_cliff_cost(0.02, 50) <= union_bound(0.02, 50) <= bc_bound(0.02, 50)
    True
    """
    eps, H, scalar = _broadcast(epsilon, horizon)
    cost = eps * H * (H + 1) / 2
    return float(cost) if scalar else cost


# -- chapter 8's figure data ----------------------------------------------------------

@dataclass(frozen=True)
class CliffCurves:
    """Measured and predicted cliff costs for one per-step error rate ε.

    ``h_measured``/``mean``/``sem`` are the Monte Carlo points (``mean`` and
    ``sem`` may be ``None`` when nothing was measured yet); ``horizon`` is a
    dense grid on which ``exact``, ``naive``, ``bound`` and ``ceiling`` are given.
    """

    epsilon: float
    h_measured: np.ndarray
    mean: np.ndarray | None
    sem: np.ndarray | None
    horizon: np.ndarray
    exact: np.ndarray
    naive: np.ndarray
    bound: np.ndarray
    ceiling: np.ndarray


def measure_cliff_costs(epsilon, horizons, n_episodes: int, rng=None):
    """Monte Carlo cost (mean, sem) at each horizon, drawn from one generator in order.

    Examples
    --------
    >>> mean, sem = measure_cliff_costs(0.02, [10, 50], 2000, np.random.default_rng(0))
    >>> mean.shape, bool((sem > 0).all())
    ((2,), True)
    """
    rng = np.random.default_rng() if rng is None else rng
    pairs = [simulate_cliff_cost(epsilon, int(h), n_episodes, rng) for h in horizons]
    mean, sem = (np.array(col, dtype=float) for col in zip(*pairs))
    return mean, sem


def _dense_grid(h_max: int, n: int = 200) -> np.ndarray:
    """About ``n`` distinct integer horizons, log-spaced from 1 to ``h_max``."""
    return np.unique(np.geomspace(1, h_max, n).round().astype(int))


def cliff_curves(epsilon, horizons=MEASURED_HORIZONS, n_episodes: int | None = 1000, rng=None,
                 mean=None, sem=None, h_max: int | None = None) -> CliffCurves:
    """Everything chapter 8's figure shows for one ε.

    Parameters
    ----------
    epsilon : per-step error rate in [0, 1]
    horizons : the horizons of the measured points
    n_episodes : episodes per measured point; ``None`` measures nothing
        (unless ``mean``/``sem`` are given)
    rng : ``np.random.Generator`` for the measurement
    mean, sem : measurements made elsewhere (e.g. by a student's own Monte
        Carlo), one per horizon; they replace the library's measurement
    h_max : right end of the dense grid (default: the largest horizon)

    Examples
    --------
    >>> c = cliff_curves(0.02, [10, 100], 500, np.random.default_rng(1))
    >>> bool((c.exact <= c.ceiling).all()), c.mean.shape
    (True, (2,))
    """
    epsilon = check_epsilon(epsilon)
    h_measured = np.array([check_horizon(h) for h in horizons], dtype=int)
    if mean is not None or sem is not None:
        if mean is None or sem is None:
            raise ValueError("give both mean and sem, or neither")
        mean = np.asarray(mean, dtype=float).reshape(-1)
        sem = np.asarray(sem, dtype=float).reshape(-1)
        if mean.shape != h_measured.shape or sem.shape != h_measured.shape:
            raise ValueError(f"mean and sem need one entry per horizon ({h_measured.size}); "
                             f"got {mean.size} and {sem.size}")
    elif n_episodes is not None:
        mean, sem = measure_cliff_costs(epsilon, h_measured, n_episodes, rng)
    grid = _dense_grid(int(h_max or h_measured.max()))
    return CliffCurves(epsilon=epsilon, h_measured=h_measured, mean=mean, sem=sem,
                       horizon=grid.astype(float), exact=expected_cliff_cost(epsilon, grid),
                       naive=naive_cost(epsilon, grid), bound=bc_bound(epsilon, grid).astype(float),
                       ceiling=grid.astype(float))


def cliff_cost_std(epsilon, horizon) -> float:
    """Exact standard deviation of one episode's cost.

    The cost is C = H − T + 1 if the first slip T ~ Geometric(ε) happens by
    step H, and 0 otherwise, so P(C = H − k + 1) = (1 − ε)^{k−1} ε for k = 1..H.
    The standard error of an n-episode mean is this std divided by √n.

    Examples
    --------
    >>> cliff_cost_std(0.0, 10), cliff_cost_std(1.0, 10)
    (0.0, 0.0)
    >>> round(cliff_cost_std(0.5, 1), 3)
    0.5
    """
    epsilon = check_epsilon(epsilon)
    horizon = check_horizon(horizon)
    k = np.arange(1, horizon + 1)
    p = (1.0 - epsilon) ** (k - 1) * epsilon
    cost = (horizon - k + 1).astype(float)
    m1 = float(p @ cost)
    m2 = float(p @ cost ** 2)
    return float(np.sqrt(max(m2 - m1 ** 2, 0.0)))


def cost_ratio(epsilon, h_from, h_to) -> dict:
    """How much the cost grows from ``h_from`` to ``h_to`` steps, by each account.

    Returns ``{"naive": ..., "bound": ..., "model": ...}``: the ratio of ε·H,
    of ε·H², and of the exact model cost J(ε, H).

    Examples
    --------
    >>> r = cost_ratio(0.02, 50, 200)
    >>> r["naive"], r["bound"], round(r["model"], 2)
    (4.0, 16.0, 8.06)
    """
    return {"naive": naive_cost(epsilon, h_to) / naive_cost(epsilon, h_from),
            "bound": bc_bound(epsilon, h_to) / bc_bound(epsilon, h_from),
            "model": expected_cliff_cost(epsilon, h_to) / expected_cliff_cost(epsilon, h_from)}


def crossover_horizon(epsilon) -> float:
    """The horizon H = 1/ε at which εH = 1: quadratic growth below it, linear above.

    Examples
    --------
    >>> crossover_horizon(0.02)
    50.0
    """
    epsilon = check_epsilon(epsilon)
    return float("inf") if epsilon == 0 else 1.0 / epsilon

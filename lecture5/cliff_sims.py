"""Arrays for chapter 8's figure: measured and predicted cliff costs over a range of horizons.

Pure computation on top of :mod:`lecture5.cliff` (numpy only). One
:class:`CliffCurves` holds everything the figure draws for one ε:

- the Monte Carlo measurement at a few horizons (mean ± standard error),
- the exact expected cost J(ε, H) = Σ_{t=1}^{H} (1 − (1 − ε)^t) on a dense grid,
- the naive prediction ε·H and the bound ε·H² (Ross & Bagnell 2010, Thm 2.1),
- the ceiling H (the cost can never exceed the number of steps).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import check_epsilon, check_horizon
from .cliff import bc_bound, expected_cliff_cost, naive_cost, simulate_cliff_cost

__all__ = ["CliffCurves", "MEASURED_HORIZONS", "cliff_curves", "measure_cliff_costs",
           "cliff_cost_std", "cost_ratio", "crossover_horizon"]

#: The horizons at which chapter 8 measures the cost: log-spaced from 5 to 2000 steps.
MEASURED_HORIZONS = (5, 10, 20, 35, 50, 75, 100, 150, 200, 300, 500, 1000, 2000)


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

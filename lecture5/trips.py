"""Chapter 0's hallway trip: is walking to the dock worth it, or is staying put better?

The robot stands on a tile of the lecture's hallway (:func:`lecture5.mdp.hallway`)
and either walks right until it reaches the dock, or stays put forever. Walking
collects the rewards r_0, ..., r_{T-1} (a step cost per move, the dock reward on
the move that arrives); staying collects 0 at every step. With the discount γ
the two scores are

    G_go(γ) = Σ_t γ^t r_t        and        G_stay(γ) = 0,

so the trip pays exactly when G_go(γ) > 0. Pure numpy: no matplotlib, no widgets.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import check_gamma
from .mdp import RIGHT, hallway

__all__ = ["trip_rewards", "discounted_rewards", "go_return", "stay_return", "go_return_curve",
           "TripComparison", "compare_trip", "signed"]


def _check_start(start, n_tiles):
    if isinstance(start, bool) or int(start) != start or not 0 <= start < n_tiles - 1:
        raise ValueError(
            f"start must be a tile index in 0..{n_tiles - 2} (not the dock, tile {n_tiles - 1}); got {start!r}")
    return int(start)


def trip_rewards(start: int = 0, n_tiles: int = 6, step_cost: float = -0.1,
                 dock_reward: float = 1.0) -> np.ndarray:
    """Rewards r_0, ..., r_{T-1} of walking right from ``start`` to the dock.

    They are read off the hallway's reward array, R[s, RIGHT] for s = start, ..., dock − 1,
    so the trip has T = (n_tiles − 1) − start moves.

    Examples
    --------
    >>> trip_rewards(start=0).tolist()
    [-0.1, -0.1, -0.1, -0.1, 1.0]
    >>> trip_rewards(start=3).tolist()
    [-0.1, 1.0]
    """
    mdp = hallway(n_tiles=n_tiles, step_cost=step_cost, dock_reward=dock_reward)
    start = _check_start(start, mdp.n_states)
    return mdp.R[start:mdp.n_states - 1, RIGHT].copy()


def discounted_rewards(rewards, gamma) -> np.ndarray:
    """Each step's contribution γ^t r_t to the return, t = 0, 1, ...

    Examples
    --------
    >>> discounted_rewards([-0.1, 1.0], 0.5).tolist()
    [-0.1, 0.5]
    """
    gamma = check_gamma(gamma)
    rewards = np.asarray(rewards, dtype=float)
    if rewards.ndim != 1:
        raise ValueError(f"rewards must be a 1-D sequence of numbers; got shape {rewards.shape}")
    return gamma ** np.arange(rewards.size) * rewards


def go_return(gamma, start: int = 0, n_tiles: int = 6, step_cost: float = -0.1,
              dock_reward: float = 1.0) -> float:
    """G_go(γ) = Σ_t γ^t r_t of the trip from ``start`` to the dock.

    Examples
    --------
    >>> round(go_return(0.9, start=1), 4)   # three costly moves, then the dock
    0.458
    >>> go_return(0.0, start=0)             # a myopic robot only sees the first cost
    -0.1
    """
    return float(discounted_rewards(trip_rewards(start, n_tiles, step_cost, dock_reward), gamma).sum())


def stay_return(gamma, n_steps: int | None = None) -> float:
    """G_stay(γ) = Σ_t γ^t · 0 = 0: staying put costs nothing and earns nothing, forever.

    ``n_steps`` (default: any) only documents that the horizon does not matter.

    Examples
    --------
    >>> stay_return(0.9)
    0.0
    """
    check_gamma(gamma)
    return 0.0


def go_return_curve(gammas, start: int = 0, n_tiles: int = 6, step_cost: float = -0.1,
                    dock_reward: float = 1.0) -> np.ndarray:
    """G_go(γ) for every γ in ``gammas`` at once (a polynomial in γ, evaluated on a grid).

    Examples
    --------
    >>> go_return_curve([0.0, 1.0], start=3).round(3).tolist()
    [-0.1, 0.9]
    """
    gammas = np.asarray(gammas, dtype=float)
    if gammas.ndim != 1 or np.any(~(gammas >= 0) | ~(gammas <= 1)):
        raise ValueError("gammas must be a 1-D array of discounts in [0, 1]")
    rewards = trip_rewards(start, n_tiles, step_cost, dock_reward)
    powers = gammas[:, None] ** np.arange(rewards.size)[None, :]
    return powers @ rewards


def signed(x: float, decimals: int = 3) -> str:
    """``x`` with a sign and ``decimals`` decimals, never showing "-0.000".

    Examples
    --------
    >>> signed(-0.00004), signed(0.3125)
    ('+0.000', '+0.312')
    """
    return f"{round(float(x), decimals) + 0.0:+.{decimals}f}"


@dataclass(frozen=True)
class TripComparison:
    """Everything chapter 0's figure shows for one discount and one start tile."""

    gamma: float
    start: int
    n_tiles: int
    rewards: np.ndarray        #: r_t of the trip, t = 0..T-1
    weighted: np.ndarray       #: γ^t r_t
    go: float                  #: G_go = Σ γ^t r_t
    stay: float                #: G_stay = 0

    @property
    def verdict(self) -> str:
        """``"go"`` if the trip scores more than staying, ``"stay"`` if less, ``"tie"`` within 1e-12."""
        if self.go > self.stay + 1e-12:
            return "go"
        if self.go < self.stay - 1e-12:
            return "stay"
        return "tie"

    @property
    def verdict_text(self) -> str:
        """One sentence saying which choice wins, and by what score."""
        head = (f"γ = {self.gamma:.2f}, from tile {self.start}: the trip scores {signed(self.go)}, "
                f"staying scores {signed(self.stay)}.")
        tail = {"go": "The trip pays: the dock's reward outweighs the discounted step costs.",
                "stay": "Staying put wins: the far-off dock looks too small next to the step costs.",
                "tie": "A tie: this γ is exactly where the trip starts to pay."}[self.verdict]
        return f"{head} {tail}"


def compare_trip(gamma, start: int = 0, n_tiles: int = 6, step_cost: float = -0.1,
                 dock_reward: float = 1.0) -> TripComparison:
    """Score "go to the dock" against "stay put" at discount γ.

    Examples
    --------
    >>> compare_trip(0.3).verdict, compare_trip(0.95).verdict
    ('stay', 'go')
    """
    gamma = check_gamma(gamma)
    rewards = trip_rewards(start, n_tiles, step_cost, dock_reward)
    weighted = discounted_rewards(rewards, gamma)
    return TripComparison(gamma=gamma, start=int(start), n_tiles=int(n_tiles), rewards=rewards,
                          weighted=weighted, go=float(weighted.sum()), stay=stay_return(gamma))

"""Rollouts and returns: discounted return, trajectories of a policy, and chapter 0's hallway trip.

- the discounted return G = Σ_t γ^t r_t, its bound r_max / (1 − γ) and partial sums;
- rollouts τ = (s_0, a_0, r_0, s_1, ...) of a policy in a tabular MDP, batches of
  seeded rollouts, and the exact chance of reaching a terminal state in time;
- the hallway trip of chapter 0: walk right to the dock, or stay put forever? Walking
  collects r_0, ..., r_{T-1} (a step cost per move, the dock reward on the move that
  arrives); staying collects 0 at every step, so the trip pays exactly when
  G_go(γ) = Σ_t γ^t r_t > 0.

Pure numpy: no matplotlib, no widgets.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass

import numpy as np

from ._validate import check_gamma, check_horizon
from .mdp import RIGHT, TabularMDP, check_policy, check_state, hallway
from .text import signed

__all__ = ["discounted_return", "discount_weights", "Trajectory", "rollout", "return_bound",
           "partial_sums", "sample_rollouts", "next_state_shares",
           "trip_rewards", "discounted_rewards", "go_return", "stay_return", "go_return_curve",
           "TripComparison", "compare_trip"]


def discount_weights(gamma, n_steps: int) -> np.ndarray:
    """The weights γ^t for t = 0, ..., n_steps - 1.

    Examples
    --------
    >>> discount_weights(0.5, 3)
    array([1.  , 0.5 , 0.25])
    """
    gamma = check_gamma(gamma)
    return gamma ** np.arange(int(n_steps))


def discounted_return(rewards, gamma) -> float:
    r"""Discounted return G = Σ_t γ^t r_t, with t starting at 0.

    Parameters
    ----------
    rewards : array_like, shape (T,)
        The rewards r_0, ..., r_{T-1} collected along one trajectory.
    gamma : float in [0, 1]
        The discount.

    Returns
    -------
    float
        G = r_0 + γ r_1 + γ² r_2 + ... (Sutton & Barto, eq. 3.8).

    Examples
    --------
    The lecture's hallway trip: three costly steps, then the dock.

    >>> round(discounted_return([-0.1, -0.1, -0.1, 1.0], 0.9), 4)
    0.458
    """
    rewards = _rewards(rewards)
    return float(discount_weights(gamma, rewards.size) @ rewards)


def _rewards(rewards) -> np.ndarray:
    rewards = np.asarray(rewards, dtype=float)
    if rewards.ndim != 1:
        raise ValueError(f"rewards must be a 1-D sequence of numbers; got shape {rewards.shape}")
    return rewards


def return_bound(r_max, gamma) -> float:
    """Upper bound on |G| for rewards bounded by r_max: Σ_t γ^t r_max = r_max / (1 − γ).

    Examples
    --------
    >>> return_bound(1.0, 0.9)
    10.000000000000002
    """
    gamma = check_gamma(gamma)
    if gamma >= 1.0:
        return float("inf")
    return float(abs(r_max)) / (1.0 - gamma)


@dataclass(frozen=True)
class Trajectory:
    """One rollout τ = (s_0, a_0, r_0, s_1, a_1, r_1, ..., s_T).

    ``states`` has one more entry than ``actions`` and ``rewards``: it ends with
    the state reached after the last action. ``len(traj)`` is the number of
    steps T.

    Examples
    --------
    >>> traj = Trajectory(states=np.array([0, 1, 2]), actions=np.array([2, 2]),
    ...                   rewards=np.array([-0.1, 1.0]))
    >>> len(traj), round(traj.discounted_return(0.9), 2)
    (2, 0.8)
    """

    states: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray

    def __len__(self) -> int:
        return int(self.actions.size)

    def discounted_return(self, gamma) -> float:
        """G of this trajectory's rewards (see :func:`discounted_return`)."""
        return discounted_return(self.rewards, gamma)


def rollout(mdp: TabularMDP, policy, start: int, horizon: int, rng=None) -> Trajectory:
    """Run ``policy`` from ``start`` for up to ``horizon`` steps.

    At each step a_t ~ π(·|s_t), r_t = R[s_t, a_t] and s_{t+1} ~ p(·|s_t, a_t).
    The rollout stops early when it reaches a terminal state.

    Parameters
    ----------
    mdp : TabularMDP
    policy : array_like, shape (S, A)
    start : int
    horizon : int >= 1
    rng : numpy.random.Generator, optional
        Source of randomness; a fresh unseeded generator if omitted. The same
        seed gives the same trajectory.

    Returns
    -------
    Trajectory
        ``states`` (T + 1,), ``actions`` (T,), ``rewards`` (T,), with
        T ≤ ``horizon``; T < ``horizon`` only if a terminal state was reached.

    Raises
    ------
    ValueError
        If the policy is not a distribution in every state, ``horizon`` is not
        a positive integer, or ``start`` is not a state index.

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> traj = rollout(mdp, toward_dock(mdp), start=0, horizon=10)
    >>> traj.states.tolist(), traj.rewards.tolist()
    ([0, 1, 2], [-0.1, 1.0])
    """
    policy = check_policy(mdp, policy)
    horizon = check_horizon(horizon)
    s = check_state(start, mdp.n_states, "start")
    rng = np.random.default_rng() if rng is None else rng
    # The step loop works on Python lists: bisect_right on a row of a CDF is np.searchsorted(...,
    # side="right") on the same floats, twenty times cheaper for rows this short (chapter 4's Monte
    # Carlo exercise and its check roll out some ten thousand episodes: half of that kernel's time).
    cum_policy = _cdf(policy).tolist()
    cum_P, R, terminal = _step_tables(mdp)
    last_action, last_state = mdp.n_actions - 1, mdp.n_states - 1
    states, actions, rewards = [s], [], []
    for _ in range(horizon):
        if terminal[s]:
            break
        u_action, u_next = rng.random(2).tolist()
        a = min(bisect_right(cum_policy[s], u_action), last_action)
        s_next = min(bisect_right(cum_P[s][a], u_next), last_state)
        actions.append(a)
        rewards.append(R[s][a])
        states.append(s_next)
        s = s_next
    return Trajectory(np.array(states, dtype=int), np.array(actions, dtype=int),
                      np.array(rewards, dtype=float))


#: :func:`_step_tables` of the MDPs rolled out last, keyed by their arrays' contents (an MDP's arrays
#: may be changed in place, so never by the object).
_TABLES: dict[tuple, tuple] = {}


def _step_tables(mdp: TabularMDP) -> tuple[list, list, list]:
    """``(CDF of P, R, terminal)`` of ``mdp`` as nested lists, for :func:`rollout`'s step loop."""
    key = (mdp.P.shape, mdp.P.tobytes(), mdp.R.tobytes(), mdp.terminal.tobytes())
    tables = _TABLES.get(key)
    if tables is None:
        if len(_TABLES) >= 32:
            _TABLES.clear()
        tables = _TABLES[key] = (_cdf(mdp.P).tolist(), mdp.R.tolist(), mdp.terminal.tolist())
    return tables


def _cdf(probs):
    """Cumulative sums along the last axis, for inverse-CDF sampling.

    Dividing by the last entry makes each CDF end at exactly 1.0, so rounding can
    never select a trailing zero-probability action or next state (u < 1 always
    lands on a positive-probability index).
    """
    cum = np.cumsum(probs, axis=-1)
    cum /= cum[..., -1:]
    return cum


def partial_sums(r_max: float, gamma, n_steps: int) -> np.ndarray:
    """S_T = Σ_{t<T} γ^t r_max for T = 1, ..., n_steps: the return of a constant reward, cut at T.

    For γ < 1 the partial sums climb towards r_max / (1 − γ) and never pass it;
    for γ = 1 they grow without bound (S_T = T r_max).

    Examples
    --------
    >>> partial_sums(1.0, 0.5, 4)
    array([1.   , 1.5  , 1.75 , 1.875])
    """
    n_steps = check_horizon(n_steps, "n_steps")
    return np.cumsum(float(r_max) * discount_weights(gamma, n_steps))


def sample_rollouts(mdp: TabularMDP, policy, start: int, horizon: int, seeds) -> list[Trajectory]:
    """One :func:`lecture5.rollout` per seed, each with its own ``np.random.default_rng(seed)``.

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> [t.states.tolist() for t in sample_rollouts(mdp, toward_dock(mdp), 0, 5, seeds=[0, 1])]
    [[0, 1, 2], [0, 1, 2]]
    """
    return [rollout(mdp, policy, start, horizon, np.random.default_rng(seed)) for seed in seeds]


def next_state_shares(trajectories, state: int, n_states: int) -> dict:
    """Empirical p(s_{t+1} | s_t = ``state``), split by the state s_{t-1} the robot came from.

    Every time t ≥ 1 at which a trajectory stands on ``state`` and takes one more step is
    counted once, in the group of its previous state s_{t-1}. If the state is Markov, every
    group estimates the same distribution, whatever the road that led there (up to
    sampling noise).

    Parameters
    ----------
    trajectories : sequence of :class:`Trajectory` (or of state sequences)
    state : int
        The state whose next steps are counted.
    n_states : int
        Number of states (the length of each share vector).

    Returns
    -------
    dict
        ``{previous state: (shares, visits)}``, sorted by previous state: ``shares[s']`` is the
        fraction of the ``visits`` steps from ``state`` that went to ``s'``.

    Examples
    --------
    >>> runs = [[0, 1, 2, 3], [2, 1, 2, 1], [3, 2, 3]]
    >>> {k: (v.tolist(), n) for k, (v, n) in next_state_shares(runs, 2, 4).items()}
    {1: ([0.0, 0.5, 0.0, 0.5], 2), 3: ([0.0, 0.0, 0.0, 1.0], 1)}
    """
    groups: dict[int, list[int]] = {}
    for run in trajectories:
        states = [int(s) for s in getattr(run, "states", run)]
        for before, now, after in zip(states, states[1:], states[2:]):
            if now == state:
                groups.setdefault(before, []).append(after)
    return {before: (np.bincount(nxt, minlength=n_states) / len(nxt), len(nxt))
            for before, nxt in sorted(groups.items())}


# -- chapter 0: the hallway trip --------------------------------------------------------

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
    start = check_state(start, mdp.n_states - 1, "start (a tile before the dock)")
    return mdp.R[start:mdp.n_states - 1, RIGHT].copy()


def discounted_rewards(rewards, gamma) -> np.ndarray:
    """Each step's contribution γ^t r_t to the return, t = 0, 1, ...

    Examples
    --------
    >>> discounted_rewards([-0.1, 1.0], 0.5).tolist()
    [-0.1, 0.5]
    """
    rewards = _rewards(rewards)
    return discount_weights(gamma, rewards.size) * rewards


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
        """One sentence saying which choice wins, and by what score (3 decimals)."""
        return self.verdict_sentence()

    def verdict_sentence(self, decimals: int = 3) -> str:
        """:attr:`verdict_text` with the scores written to ``decimals`` decimals.

        Examples
        --------
        >>> compare_trip(0.5, start=3).verdict_sentence(2).split(":")[1]
        ' the trip scores +0.40, staying scores +0.00. The trip pays'
        """
        head = (f"γ = {self.gamma:.2f}, from tile {self.start}: the trip scores {signed(self.go, decimals)}, "
                f"staying scores {signed(self.stay, decimals)}.")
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

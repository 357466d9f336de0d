"""Discounted return and trajectories (rollouts) of a policy in a tabular MDP."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import check_gamma, check_horizon
from .mdp import TabularMDP, check_policy

__all__ = ["discounted_return", "discount_weights", "Trajectory", "rollout", "return_bound"]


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
    rewards = np.asarray(rewards, dtype=float)
    if rewards.ndim != 1:
        raise ValueError(f"rewards must be a 1-D sequence of numbers; got shape {rewards.shape}")
    return float(discount_weights(gamma, rewards.size) @ rewards)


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
    if (isinstance(start, (bool, np.bool_)) or not isinstance(start, (int, np.integer))
            or not 0 <= start < mdp.n_states):
        raise ValueError(f"start must be a state index in 0..{mdp.n_states - 1}; got {start!r}")
    rng = np.random.default_rng() if rng is None else rng
    # Inverse-CDF sampling. Dividing by the last entry makes each CDF end at
    # exactly 1.0, so rounding can never select a trailing zero-probability
    # action or next state (u < 1 always lands on a positive-probability index).
    cum_policy = np.cumsum(policy, axis=1)
    cum_policy /= cum_policy[:, -1:]
    cum_P = np.cumsum(mdp.P, axis=2)
    cum_P /= cum_P[:, :, -1:]
    s = int(start)
    states, actions, rewards = [s], [], []
    for _ in range(horizon):
        if mdp.terminal[s]:
            break
        u_action, u_next = rng.random(2)
        a = min(int(np.searchsorted(cum_policy[s], u_action, side="right")), mdp.n_actions - 1)
        s_next = min(int(np.searchsorted(cum_P[s, a], u_next, side="right")), mdp.n_states - 1)
        actions.append(a)
        rewards.append(float(mdp.R[s, a]))
        states.append(s_next)
        s = s_next
    return Trajectory(np.array(states, dtype=int), np.array(actions, dtype=int),
                      np.array(rewards, dtype=float))

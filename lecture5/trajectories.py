"""Chapter 2's computations: the 0.8-right / 0.2-left policy, batches of seeded rollouts,
the written form of a trajectory τ, and the exact chance of reaching the dock in time.

Pure numpy: no matplotlib, no widgets.
"""

from __future__ import annotations

import numpy as np

from ._validate import check_horizon, check_probability
from .evaluation import policy_transition
from .mdp import LEFT, RIGHT, STAY, TabularMDP, check_policy
from .returns import Trajectory, rollout

__all__ = ["right_left_policy", "sample_rollouts", "format_trajectory", "reach_probability"]


def right_left_policy(mdp: TabularMDP, p_right: float = 0.8) -> np.ndarray:
    """The stochastic hallway policy π(right|s) = p_right, π(left|s) = 1 − p_right.

    On terminal states (the dock) it stays, so that every row is a distribution.

    Examples
    --------
    >>> from lecture5.mdp import hallway
    >>> right_left_policy(hallway(n_tiles=3))
    array([[0.2, 0. , 0.8],
           [0.2, 0. , 0.8],
           [0. , 1. , 0. ]])
    """
    p_right = check_probability(p_right, "p_right")
    if mdp.n_actions != 3:
        raise ValueError(f"this policy needs the hallway's 3 actions (left, stay, right); the MDP has {mdp.n_actions}")
    policy = np.zeros((mdp.n_states, mdp.n_actions))
    policy[:, RIGHT] = p_right
    policy[:, LEFT] = 1.0 - p_right
    policy[mdp.terminal] = 0.0
    policy[mdp.terminal, STAY] = 1.0
    return policy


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


def format_trajectory(trajectory: Trajectory, mdp: TabularMDP) -> str:
    """τ = (s_0, a_0, s_1, a_1, ..., s_T) written out with the MDP's state and action names.

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> format_trajectory(rollout(mdp, toward_dock(mdp), 0, 5), mdp)
    'τ = (A, right, B, right, DOCK)'
    """
    parts = []
    for s, a in zip(trajectory.states[:-1], trajectory.actions):
        parts += [mdp.state_names[s], mdp.action_names[a]]
    parts.append(mdp.state_names[trajectory.states[-1]])
    return "τ = (" + ", ".join(parts) + ")"


def reach_probability(mdp: TabularMDP, policy, start: int, horizon: int) -> float:
    """Exact probability that the robot is on a terminal state after ``horizon`` steps.

    Terminal states are absorbing, so this is also the chance of reaching one
    *within* ``horizon`` steps: Σ over terminal s' of (P_π^H)[start, s'].

    Examples
    --------
    >>> from lecture5.mdp import hallway
    >>> mdp = hallway()
    >>> round(reach_probability(mdp, right_left_policy(mdp), start=3, horizon=2), 4)
    0.64
    """
    policy = check_policy(mdp, policy)
    horizon = check_horizon(horizon)
    if isinstance(start, bool) or int(start) != start or not 0 <= start < mdp.n_states:
        raise ValueError(f"start must be a state index in 0..{mdp.n_states - 1}; got {start!r}")
    reach = np.linalg.matrix_power(policy_transition(mdp, policy), horizon)[int(start)]
    return float(reach[mdp.terminal].sum())

"""Finite MDPs as dense arrays, the lecture's hallway, its policies and the course's practice MDP.

An MDP here is the tuple (S, A, p, r) stored as two arrays:
``P[s, a, s_next]`` = p(s' | s, a) and ``R[s, a]`` = r(s, a), the expected
reward of taking action ``a`` in state ``s``. Terminal states are absorbing and
are worth 0 once reached. The discount γ is not part of the MDP object: it
rides along in the objective, so every evaluation function takes it.
"""

from __future__ import annotations

import numbers
from typing import Sequence

import numpy as np

from ._validate import as_float_array, check_horizon, check_probability

__all__ = [
    "LEFT", "STAY", "RIGHT", "HALLWAY_ACTIONS",
    "TabularMDP", "hallway", "toward_dock", "stay_put", "lean_toward_dock", "check_policy",
    "check_state", "practice_mdp",
]

#: The one action order of the whole project (hallway MDPs).
LEFT, STAY, RIGHT = 0, 1, 2
HALLWAY_ACTIONS = ("left", "stay", "right")

_ATOL = 1e-8


class TabularMDP:
    """A finite Markov decision process with dense transition and reward arrays.

    Parameters
    ----------
    P : array_like, shape (S, A, S)
        ``P[s, a, s_next]`` = p(s' | s, a). Every row ``P[s, a, :]`` is a
        probability distribution: entries are non-negative and sum to 1
        (within 1e-8).
    R : array_like, shape (S, A)
        ``R[s, a]`` = r(s, a) = E[r | s, a], the expected one-step reward.
    terminal : array_like of bool, shape (S,), optional
        Mask of absorbing terminal states, whose value is 0. Default: none.
    state_names, action_names : sequence of str, optional
        Labels used by plots and printouts.

    Attributes
    ----------
    P, R, terminal, n_states, n_actions, state_names, action_names

    Raises
    ------
    ValueError
        If a shape is wrong, a row of ``P`` is not a distribution, or an entry
        is not finite.

    Examples
    --------
    A two-state chain where action 0 moves from state 0 to the terminal state 1:

    >>> mdp = TabularMDP(P=[[[0.0, 1.0]], [[0.0, 1.0]]], R=[[1.0], [0.0]],
    ...                  terminal=[False, True])
    >>> mdp.n_states, mdp.n_actions
    (2, 1)
    >>> TabularMDP(P=[[[0.5, 0.4]], [[0.0, 1.0]]], R=[[0.0], [0.0]])
    Traceback (most recent call last):
    ...
    ValueError: each row P[s, a, :] must sum to 1 (within 1e-08); P[0, 0, :] sums to 0.9
    """

    def __init__(self, P, R, terminal=None, state_names: Sequence[str] | None = None,
                 action_names: Sequence[str] | None = None):
        P = as_float_array(P, "P", "shape (S, A, S)")
        R = as_float_array(R, "R", "shape (S, A)")
        if P.ndim != 3 or P.shape[0] != P.shape[2] or P.shape[0] == 0 or P.shape[1] == 0:
            raise ValueError(
                f"P must have shape (S, A, S) with S, A >= 1; got shape {P.shape}")
        n_states, n_actions = P.shape[0], P.shape[1]
        if R.shape != (n_states, n_actions):
            raise ValueError(
                f"R must have shape (S, A) = ({n_states}, {n_actions}) to match P; got shape {R.shape}")
        if not np.all(np.isfinite(P)):
            raise ValueError("P must contain only finite numbers; got NaN or inf")
        if not np.all(np.isfinite(R)):
            raise ValueError("R must contain only finite numbers; got NaN or inf")
        if np.any(P < 0):
            s, a, t = np.argwhere(P < 0)[0]
            raise ValueError(
                f"P must have non-negative entries; got P[{s}, {a}, {t}] = {P[s, a, t]:g}")
        sums = P.sum(axis=2)
        bad = np.abs(sums - 1.0) > _ATOL
        if np.any(bad):
            s, a = np.argwhere(bad)[0]
            raise ValueError(
                f"each row P[s, a, :] must sum to 1 (within {_ATOL:g}); "
                f"P[{s}, {a}, :] sums to {sums[s, a]:.10g}")
        if terminal is None:
            terminal = np.zeros(n_states, dtype=bool)
        terminal = np.asarray(terminal)
        if terminal.shape != (n_states,) or terminal.dtype.kind not in "bi":
            raise ValueError(
                f"terminal must be a boolean mask of shape ({n_states},); "
                f"got shape {terminal.shape} and dtype {terminal.dtype}")
        if terminal.dtype.kind == "i" and not np.isin(terminal, (0, 1)).all():
            raise ValueError(f"terminal must be a boolean mask; got values {np.unique(terminal)}")
        self.P = P
        self.R = R
        self.terminal = terminal.astype(bool)
        self.n_states = n_states
        self.n_actions = n_actions
        self.state_names = _names(state_names, n_states, "state_names", "s")
        self.action_names = _names(action_names, n_actions, "action_names", "a")

    def __repr__(self) -> str:
        return (f"TabularMDP(n_states={self.n_states}, n_actions={self.n_actions}, "
                f"terminal={np.flatnonzero(self.terminal).tolist()})")

    @classmethod
    def from_gymnasium(cls, table, n_states: int | None = None, n_actions: int | None = None,
                       **names) -> "TabularMDP":
        """Build an MDP from Gymnasium's table ``P[s][a] = [(prob, next_state, reward, terminated), ...]``.

        This is the format of ``env.unwrapped.P`` in Gymnasium's toy-text
        environments (FrozenLake, CliffWalking, Taxi). Outcomes that share a
        next state are added up, and the expected reward is

            r(s, a) = Σ_k prob_k · reward_k

        over the listed outcomes k. A state is terminal if a transition marked
        ``terminated`` leads into it; its value is then 0, as when a Gymnasium
        episode ends there. Gymnasium itself is never imported: pass the table,
        or an environment (or wrapper) whose ``unwrapped`` has a ``.P`` table.

        Parameters
        ----------
        table : dict or list, or a Gymnasium environment
            ``table[s][a]`` is a list of ``(prob, next_state, reward, terminated)``.
        n_states, n_actions : int, optional
            Sizes, if not every state or action appears in ``table``. For an
            environment they default to ``observation_space.n`` and
            ``action_space.n``.
        **names
            ``state_names`` and ``action_names``, passed on to the constructor.

        Raises
        ------
        ValueError
            If an outcome is not a 4-tuple, a next state or action lies outside
            the sizes, or the resulting ``P`` is not a valid transition array.

        Examples
        --------
        >>> table = {0: {0: [(0.5, 1, 1.0, True), (0.5, 0, 0.0, False)]},
        ...          1: {0: [(1.0, 1, 0.0, True)]}}
        >>> mdp = TabularMDP.from_gymnasium(table)
        >>> mdp.P[0, 0], mdp.R[0, 0], mdp.terminal.tolist()
        (array([0.5, 0.5]), np.float64(0.5), [False, True])
        """
        if not isinstance(table, (dict, list, tuple)):
            inner = getattr(table, "unwrapped", table)
            if not isinstance(getattr(inner, "P", None), (dict, list, tuple)):
                raise ValueError(
                    "from_gymnasium expects a table P[s][a] = [(prob, next_state, reward, terminated), ...] "
                    f"or an environment with a .P table; got {type(table).__name__}")
            if n_states is None:
                n_states = getattr(getattr(inner, "observation_space", None), "n", None)
            if n_actions is None:
                n_actions = getattr(getattr(inner, "action_space", None), "n", None)
            table = inner.P
        P, R, terminal = _gymnasium_arrays(table, n_states, n_actions)
        # a state or action missing from the table keeps an all-zero row, which the
        # constructor reports as a row of P that does not sum to 1
        return cls(P, R, terminal=terminal, **names)


def _gymnasium_arrays(table, n_states, n_actions):
    """P, R and the terminal mask of a Gymnasium table ``P[s][a] = [(prob, next_state, reward, terminated)]``."""
    states = list(table.keys()) if isinstance(table, dict) else list(range(len(table)))
    if not states:
        raise ValueError("from_gymnasium expects a non-empty table P[s][a]; got an empty one")
    rows = {s: table[s] for s in states}
    actions = {s: (list(row.keys()) if isinstance(row, dict) else list(range(len(row))))
               for s, row in rows.items()}
    if n_states is None:
        n_states = max(int(s) for s in states) + 1
    if n_actions is None:
        n_actions = max((int(a) + 1 for acts in actions.values() for a in acts), default=0)
    n_states, n_actions = int(n_states), int(n_actions)
    P = np.zeros((n_states, n_actions, n_states))
    R = np.zeros((n_states, n_actions))
    terminal = np.zeros(n_states, dtype=bool)
    for s, row in rows.items():
        if not 0 <= s < n_states:
            raise ValueError(f"state {s!r} of the table lies outside 0..{n_states - 1}")
        for a in actions[s]:
            if not 0 <= a < n_actions:
                raise ValueError(f"action {a!r} at P[{s}] lies outside 0..{n_actions - 1}")
            for outcome in row[a]:
                if len(outcome) != 4:
                    raise ValueError(
                        "each outcome must be (prob, next_state, reward, terminated); "
                        f"got {outcome!r} at P[{s}][{a}]")
                prob, s_next, reward, done = outcome
                try:
                    s_next = check_state(s_next, n_states, "next_state")
                except ValueError as err:
                    raise ValueError(f"{err} at P[{s}][{a}]") from None
                P[s, a, s_next] += prob
                R[s, a] += prob * reward
                if done:
                    terminal[s_next] = True
    return P, R, terminal


def check_state(state, n_states: int, name: str = "state") -> int:
    """Return ``state`` as an ``int`` in 0..n_states-1, or raise ``ValueError``.

    Integers pass, and so do floats with an integer value; booleans do not.

    Examples
    --------
    >>> check_state(2, 3, "start"), check_state(1.0, 3, "start")
    (2, 1)
    >>> check_state(3, 3, "start")
    Traceback (most recent call last):
    ...
    ValueError: start must be a state index in 0..2; got 3
    """
    ok = isinstance(state, (numbers.Real, np.integer, np.floating)) and not isinstance(state, (bool, np.bool_))
    if not (ok and np.isfinite(state) and int(state) == state and 0 <= state < n_states):
        raise ValueError(f"{name} must be a state index in 0..{n_states - 1}; got {state!r}")
    return int(state)


def _names(names, n, what, prefix):
    if names is None:
        return tuple(f"{prefix}{i}" for i in range(n))
    names = tuple(str(x) for x in names)
    if len(names) != n:
        raise ValueError(f"{what} must have {n} entries; got {len(names)}")
    return names


def hallway(n_tiles: int = 6, step_cost: float = -0.1, dock_reward: float = 1.0) -> TabularMDP:
    """The lecture's hallway: tiles 0..n_tiles-1, with a terminal dock on the last tile.

    Actions are ``LEFT, STAY, RIGHT`` = 0, 1, 2. A move (left or right) costs
    ``step_cost``, except the move that arrives at the dock, which pays
    ``dock_reward``. Staying costs nothing: the myopic robot's "freeze".
    Stepping left on tile 0 bumps the wall: the robot stays and still pays
    ``step_cost``. The lecture's A → B → DOCK chain is ``hallway(n_tiles=3)``.

    Examples
    --------
    >>> mdp = hallway(n_tiles=3)
    >>> mdp.state_names
    ('A', 'B', 'DOCK')
    >>> mdp.R[1, RIGHT], mdp.R[0, RIGHT], mdp.R[0, STAY]
    (np.float64(1.0), np.float64(-0.1), np.float64(0.0))
    """
    try:
        n = check_horizon(n_tiles, "n_tiles")
    except ValueError:
        n = 0
    if n < 2:
        raise ValueError(f"n_tiles must be an integer >= 2 (one tile plus the dock); got {n_tiles!r}")
    dock = n - 1
    P = np.zeros((n, 3, n))
    R = np.zeros((n, 3))
    for s in range(n):
        if s == dock:
            P[s, :, s] = 1.0  # absorbing; worth 0 once reached
            continue
        moves = {LEFT: max(s - 1, 0), STAY: s, RIGHT: s + 1}
        for a, s_next in moves.items():
            P[s, a, s_next] = 1.0
            if a != STAY:
                R[s, a] = dock_reward if s_next == dock else step_cost
    terminal = np.zeros(n, dtype=bool)
    terminal[dock] = True
    if n == 3:
        names = ("A", "B", "DOCK")
    else:
        names = tuple(f"tile {i}" for i in range(n - 1)) + ("DOCK",)
    return TabularMDP(P, R, terminal=terminal, state_names=names, action_names=HALLWAY_ACTIONS)


def toward_dock(mdp: TabularMDP) -> np.ndarray:
    """The deterministic policy "always step right", as an (S, A) array π(a|s).

    Examples
    --------
    >>> toward_dock(hallway(n_tiles=3))
    array([[0., 0., 1.],
           [0., 0., 1.],
           [0., 0., 1.]])
    """
    return _always(mdp, RIGHT)


def stay_put(mdp: TabularMDP) -> np.ndarray:
    """The deterministic policy "always stay", as an (S, A) array π(a|s).

    Examples
    --------
    >>> stay_put(hallway(n_tiles=3))[0]
    array([0., 1., 0.])
    """
    return _always(mdp, STAY)


def lean_toward_dock(mdp: TabularMDP, p_right: float = 0.8) -> np.ndarray:
    """The stochastic hallway policy: step right with probability ``p_right``, else step left.

    On terminal states (the dock) it stays, so that every row is a distribution
    that a robot on the dock would follow; the dock is absorbing and worth 0, so
    this row changes no value.

    Parameters
    ----------
    mdp : TabularMDP
        A hallway (3 actions: left, stay, right).
    p_right : float in [0, 1]

    Returns
    -------
    ndarray, shape (S, A)
        π(right|s) = p_right and π(left|s) = 1 − p_right on every non-terminal state.

    Examples
    --------
    >>> lean_toward_dock(hallway(n_tiles=3))
    array([[0.2, 0. , 0.8],
           [0.2, 0. , 0.8],
           [0. , 1. , 0. ]])
    """
    p_right = check_probability(p_right, "p_right")
    policy = _hallway_policy(mdp)
    policy[:, RIGHT] = p_right
    policy[:, LEFT] = 1.0 - p_right
    policy[mdp.terminal] = 0.0
    policy[mdp.terminal, STAY] = 1.0
    return policy


def _always(mdp, action):
    policy = _hallway_policy(mdp)
    policy[:, action] = 1.0
    return policy


def _hallway_policy(mdp):
    """An all-zero (S, A) policy array, after checking that the MDP has the hallway's 3 actions."""
    if mdp.n_actions != 3:
        raise ValueError(
            f"this policy needs the hallway's 3 actions (left, stay, right); the MDP has {mdp.n_actions}")
    return np.zeros((mdp.n_states, mdp.n_actions))


def check_policy(mdp: TabularMDP, policy) -> np.ndarray:
    """Return ``policy`` as an (S, A) float array, or raise ``ValueError``.

    A policy π(a|s) must be a distribution over actions in every state:
    non-negative entries and rows that sum to 1 (within 1e-8).

    Examples
    --------
    >>> check_policy(hallway(n_tiles=3), [[0.5, 0.5, 0.0]] * 2 + [[0, 0, 1]])[0]
    array([0.5, 0.5, 0. ])
    """
    expected = (mdp.n_states, mdp.n_actions)
    policy = as_float_array(policy, "policy", f"shape (S, A) = {expected}")
    if policy.shape != expected:
        raise ValueError(f"policy must have shape (S, A) = {expected}; got shape {policy.shape}")
    if not (np.isfinite(policy).all() and (policy >= 0).all()):
        s = int(np.argwhere(~np.isfinite(policy) | (policy < 0))[0][0])
        raise ValueError(
            f"policy must be a distribution over actions in every state; state {s} has entries {policy[s]}")
    sums = policy.sum(axis=1)
    bad = np.abs(sums - 1.0) > _ATOL
    if bad.any():
        s = int(np.flatnonzero(bad)[0])
        raise ValueError(
            "policy must be a distribution over actions in every state (rows summing to 1); "
            f"state {s} sums to {sums[s]:.10g}")
    return policy


def practice_mdp() -> TabularMDP:
    """A small random-looking MDP with 2 actions, stochastic moves and a terminal state with a reward
    row of its own (so that holding terminal values at 0 matters).

    Course data: chapter 5's checks test a student's backup on it.

    Examples
    --------
    >>> practice_mdp()
    TabularMDP(n_states=4, n_actions=2, terminal=[3])
    """
    P = np.array([
        [[0.7, 0.3, 0.0, 0.0], [0.1, 0.0, 0.5, 0.4]],
        [[0.0, 0.2, 0.8, 0.0], [0.5, 0.0, 0.0, 0.5]],
        [[0.3, 0.0, 0.3, 0.4], [0.0, 0.6, 0.2, 0.2]],
        [[0.0, 0.0, 0.0, 1.0], [0.5, 0.0, 0.0, 0.5]],
    ])
    R = np.array([[0.5, -1.0], [2.0, 0.0], [-0.5, 1.5], [3.0, 3.0]])
    return TabularMDP(P, R, terminal=[False, False, False, True],
                      state_names=("s0", "s1", "s2", "end"), action_names=("a0", "a1"))

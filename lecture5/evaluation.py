"""Policy evaluation: Bellman backups, sweeps to the fixed point, and the exact solve.

For a policy π the Bellman expectation equation (Sutton & Barto, eq. 4.4) is

    V(s) = Σ_a π(a|s) [ r(s, a) + γ Σ_s' p(s'|s, a) V(s') ],

or, in matrix form, V = r_π + γ P_π V, with V held at 0 on terminal states.
This module solves it three ways: sweep by sweep (:func:`bellman_backup`,
:func:`evaluation_sweeps`, :func:`policy_evaluation`, the chapter 5 stepper
:class:`BackupStepper`), exactly (:func:`evaluate_exact`, :func:`q_values`,
:func:`return_variance`), and by Monte Carlo (:func:`mc_returns`,
:func:`running_estimate`).
"""

from __future__ import annotations

import numbers

import numpy as np

from ._validate import check_count, check_gamma, check_horizon
from .mdp import TabularMDP, check_policy, check_state
from .returns import discount_weights, rollout

__all__ = [
    "policy_reward", "policy_transition", "bellman_backup", "policy_evaluation",
    "evaluation_sweeps", "evaluate_exact", "q_values", "reach_probability",
    "BackupStepper", "mc_returns", "running_estimate", "return_variance",
]


def policy_reward(mdp: TabularMDP, policy) -> np.ndarray:
    """r_π(s) = Σ_a π(a|s) r(s, a), with 0 on terminal states.

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> policy_reward(mdp, toward_dock(mdp))
    array([-0.1,  1. ,  0. ])
    """
    policy = check_policy(mdp, policy)
    r = np.einsum("sa,sa->s", policy, mdp.R)
    r[mdp.terminal] = 0.0
    return r


def policy_transition(mdp: TabularMDP, policy) -> np.ndarray:
    """P_π(s, s') = Σ_a π(a|s) p(s'|s, a).

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> policy_transition(mdp, toward_dock(mdp))[0]
    array([0., 1., 0.])
    """
    policy = check_policy(mdp, policy)
    return np.einsum("sa,sat->st", policy, mdp.P)


def _check_values(mdp, V):
    V = np.asarray(V, dtype=float)
    if V.shape != (mdp.n_states,):
        raise ValueError(f"V must have shape (S,) = ({mdp.n_states},); got shape {V.shape}")
    return V


def _check_terminates(mdp, P_pi):
    """For γ = 1 the values are finite only if a terminal state is reached with probability 1."""
    reach = mdp.terminal.copy()
    if not reach.any():
        raise ValueError(
            "gamma = 1 needs a policy that reaches a terminal state with probability 1; "
            "this MDP has no terminal state (use gamma < 1)")
    # Breadth-first search backwards from the terminal states over the edges
    # s -> s' with P_pi(s, s') > 0: each state enters the frontier once, O(S^2).
    # In a finite chain, "every state has a path to a terminal state" is the same
    # as "a terminal state is reached with probability 1".
    support = P_pi > 0
    frontier = np.flatnonzero(reach)
    while frontier.size:
        new = support[:, frontier].any(axis=1) & ~reach
        reach |= new
        frontier = np.flatnonzero(new)
    if not reach.all():
        stuck = np.flatnonzero(~reach).tolist()
        raise ValueError(
            "gamma = 1 needs a policy that reaches a terminal state with probability 1; "
            f"from states {stuck} no terminal state is ever reached (use gamma < 1)")


def bellman_backup(mdp: TabularMDP, policy, V, gamma) -> np.ndarray:
    """One synchronous sweep of the Bellman expectation backup, V ← r_π + γ P_π V.

    Terminal states are held at 0.

    Examples
    --------
    The A → B → DOCK chain: after one sweep from zeros only B knows about the dock.

    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> V1 = bellman_backup(mdp, toward_dock(mdp), [0.0, 0.0, 0.0], 0.9)
    >>> V1.round(3)
    array([-0.1,  1. ,  0. ])
    >>> bellman_backup(mdp, toward_dock(mdp), V1, 0.9).round(3)
    array([0.8, 1. , 0. ])
    """
    gamma = check_gamma(gamma)
    V = _check_values(mdp, V)
    return _backup(policy_reward(mdp, policy), policy_transition(mdp, policy), V, gamma, mdp.terminal)


def _backup(r_pi, P_pi, V, gamma, terminal):
    V_new = r_pi + gamma * (P_pi @ V)
    V_new[terminal] = 0.0
    return V_new


def evaluation_sweeps(mdp: TabularMDP, policy, gamma, n_sweeps: int, V0=None) -> np.ndarray:
    """The sweep-by-sweep history of iterative policy evaluation.

    Returns an array of shape (n_sweeps + 1, S) whose row k is V_k, the values
    after k synchronous backups from V_0 (zeros unless ``V0`` is given).

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> evaluation_sweeps(mdp, toward_dock(mdp), 0.9, n_sweeps=2).round(3)
    array([[ 0. ,  0. ,  0. ],
           [-0.1,  1. ,  0. ],
           [ 0.8,  1. ,  0. ]])
    """
    gamma = check_gamma(gamma)
    n_sweeps = check_count(n_sweeps, "n_sweeps")
    r_pi, P_pi = policy_reward(mdp, policy), policy_transition(mdp, policy)
    history = np.empty((n_sweeps + 1, mdp.n_states))
    history[0] = 0.0 if V0 is None else _check_values(mdp, V0)
    history[0][mdp.terminal] = 0.0
    for k in range(n_sweeps):
        history[k + 1] = _backup(r_pi, P_pi, history[k], gamma, mdp.terminal)
    return history


def policy_evaluation(mdp: TabularMDP, policy, gamma, tol: float = 1e-10,
                      max_sweeps: int = 10_000, return_history: bool = False):
    """Iterative policy evaluation: sweep V ← r_π + γ P_π V until it stops moving.

    Stops when max_s |V_{k+1}(s) − V_k(s)| < ``tol`` (Sutton & Barto §4.1).

    Parameters
    ----------
    mdp : TabularMDP
    policy : array_like, shape (S, A)
    gamma : float in [0, 1]
        γ = 1 is allowed only if the policy reaches a terminal state with
        probability 1 from every state; otherwise ``ValueError``.
    tol : float
    max_sweeps : int
    return_history : bool
        If true, also return the (n_sweeps + 1, S) history of V_k.

    Returns
    -------
    V : ndarray, shape (S,)
    history : ndarray, shape (k + 1, S)
        Only if ``return_history``.

    Raises
    ------
    ValueError
        If ``gamma`` is outside [0, 1], the policy is not a distribution in
        every state, or γ = 1 and some state never reaches a terminal state
        (checked up front by a graph search, so it raises instead of looping).
    RuntimeError
        If the sweeps have not converged after ``max_sweeps``.

    Examples
    --------
    >>> from lecture5.mdp import hallway, stay_put, toward_dock
    >>> mdp = hallway()
    >>> policy_evaluation(mdp, toward_dock(mdp), gamma=0.9).round(4)
    array([0.3122, 0.458 , 0.62  , 0.8   , 1.    , 0.    ])
    >>> V, history = policy_evaluation(mdp, toward_dock(mdp), 0.9, return_history=True)
    >>> history.shape  # V_0 = 0, five sweeps carry the dock back, one more sees no change
    (7, 6)
    >>> policy_evaluation(mdp, stay_put(mdp), gamma=1.0)
    Traceback (most recent call last):
    ...
    ValueError: gamma = 1 needs a policy that reaches a terminal state with probability 1; from states [0, 1, 2, 3, 4] no terminal state is ever reached (use gamma < 1)
    """
    gamma = check_gamma(gamma)
    max_sweeps = check_horizon(max_sweeps, "max_sweeps")
    if (isinstance(tol, bool) or not isinstance(tol, (numbers.Real, np.floating, np.integer))
            or not tol > 0):
        raise ValueError(f"tol must be a positive number; got {tol!r}")
    r_pi, P_pi = policy_reward(mdp, policy), policy_transition(mdp, policy)
    if gamma == 1.0:
        _check_terminates(mdp, P_pi)
    history = _sweep_until(r_pi, P_pi, gamma, mdp.terminal, tol, max_sweeps)
    return (history[-1], np.array(history)) if return_history else history[-1]


def _sweep_until(r_pi, P_pi, gamma, terminal, tol, max_sweeps) -> list:
    """V_0 = 0, V_1, ... up to the first sweep that moves no value by ``tol`` or more."""
    history = [np.zeros(r_pi.shape[0])]
    for _ in range(max_sweeps):
        history.append(_backup(r_pi, P_pi, history[-1], gamma, terminal))
        delta = float(np.max(np.abs(history[-1] - history[-2])))
        if delta < tol:
            return history
    raise RuntimeError(
        f"policy evaluation did not converge within max_sweeps={max_sweeps} sweeps "
        f"(last change {delta:.3g}, tol {tol:g}); raise max_sweeps or use evaluate_exact")


def evaluate_exact(mdp: TabularMDP, policy, gamma) -> np.ndarray:
    """Exact policy evaluation by one linear solve: (I − γ P_π) V = r_π on non-terminal states.

    Terminal states are worth 0, so only the non-terminal block is solved.

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> evaluate_exact(mdp, toward_dock(mdp), 0.9).round(6)
    array([0.8, 1. , 0. ])
    """
    gamma = check_gamma(gamma)
    r_pi, P_pi = policy_reward(mdp, policy), policy_transition(mdp, policy)
    if gamma == 1.0:
        _check_terminates(mdp, P_pi)
    live = ~mdp.terminal
    V = np.zeros(mdp.n_states)
    A = np.eye(int(live.sum())) - gamma * P_pi[np.ix_(live, live)]
    V[live] = np.linalg.solve(A, r_pi[live])
    return V


def q_values(mdp: TabularMDP, V, gamma) -> np.ndarray:
    """Action values from state values: Q(s, a) = r(s, a) + γ Σ_s' p(s'|s, a) V(s').

    Rows of terminal states are 0.

    Examples
    --------
    >>> from lecture5.mdp import hallway
    >>> q_values(hallway(n_tiles=3), [0.8, 1.0, 0.0], 0.9).round(3)
    array([[0.62, 0.72, 0.8 ],
           [0.62, 0.9 , 1.  ],
           [0.  , 0.  , 0.  ]])
    """
    gamma = check_gamma(gamma)
    V = _check_values(mdp, V)
    Q = mdp.R + gamma * (mdp.P @ V)
    Q[mdp.terminal] = 0.0
    return Q


class BackupStepper:
    """Iterative policy evaluation, one synchronous sweep at a time (the chapter 5 stepper).

    Starts from V_0 = 0. Each :meth:`step` applies V_{k+1} = r_π + γ P_π V_k
    (terminal states held at 0) and remembers how much every state moved.

    Attributes
    ----------
    V : ndarray, shape (S,)
        The current values V_k.
    sweeps : int
        k, the number of sweeps applied since the last reset.
    change : ndarray, shape (S,)
        |V_k − V_{k−1}| of the last sweep (zeros after a reset).
    exact : ndarray, shape (S,)
        The fixed point V^π the sweeps converge to.

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> stepper = BackupStepper(mdp, toward_dock(mdp), 0.9)
    >>> stepper.step().round(3).tolist(), stepper.step().round(3).tolist(), stepper.sweeps
    ([-0.1, 1.0, 0.0], [0.8, 1.0, 0.0], 2)
    """

    def __init__(self, mdp: TabularMDP, policy, gamma):
        self.mdp = mdp
        self.policy = check_policy(mdp, policy)
        self.gamma = check_gamma(gamma)
        self.exact = evaluate_exact(mdp, self.policy, self.gamma)
        self.reset()

    def reset(self) -> np.ndarray:
        """Back to V_0 = 0 and zero sweeps."""
        self.V = np.zeros(self.mdp.n_states)
        self.change = np.zeros(self.mdp.n_states)
        self.sweeps = 0
        return self.V

    def step(self) -> np.ndarray:
        """Apply one sweep and return the new values."""
        V_new = bellman_backup(self.mdp, self.policy, self.V, self.gamma)
        self.change = np.abs(V_new - self.V)
        self.V = V_new
        self.sweeps += 1
        return self.V

    @property
    def max_change(self) -> float:
        """max_s |V_k(s) − V_{k−1}(s)| of the last sweep."""
        return float(self.change.max())

    @property
    def max_error(self) -> float:
        """max_s |V_k(s) − V^π(s)|, the distance to the fixed point."""
        return float(np.max(np.abs(self.V - self.exact)))


# -- Monte Carlo ------------------------------------------------------------------------

def mc_returns(mdp: TabularMDP, policy, start: int, gamma, n_episodes: int, rng=None,
               horizon: int = 200) -> np.ndarray:
    """Sampled discounted returns G^(i) of ``n_episodes`` rollouts of ``policy`` from ``start``.

    Their mean is the Monte Carlo estimate of V^π(start) (Sutton & Barto §5.1).
    Each episode runs until the terminal state or ``horizon`` steps.

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> mc_returns(mdp, toward_dock(mdp), 0, 0.9, 3, np.random.default_rng(0)).round(3)
    array([0.8, 0.8, 0.8])
    """
    gamma = check_gamma(gamma)
    n_episodes = check_horizon(n_episodes, "n_episodes")
    rng = np.random.default_rng() if rng is None else rng
    weights = discount_weights(gamma, check_horizon(horizon))
    out = np.empty(n_episodes)
    for i in range(n_episodes):
        rewards = rollout(mdp, policy, start, horizon, rng).rewards
        out[i] = weights[:rewards.size] @ rewards
    return out


def running_estimate(samples):
    """Running mean and standard error of a sequence of samples.

    Returns ``(mean, se)``, two arrays of the samples' length: ``mean[k]`` is the
    average of the first k + 1 samples and ``se[k]`` its standard error
    s / √(k + 1), with s the sample standard deviation (``se[0]`` is ``nan``).

    Examples
    --------
    >>> mean, se = running_estimate([1.0, 3.0, 2.0])
    >>> mean.tolist(), se.round(3).tolist()[1:]
    ([1.0, 2.0, 2.0], [1.0, 0.577])
    """
    x = np.asarray(samples, dtype=float)
    if x.ndim != 1 or x.size == 0:
        raise ValueError(f"samples must be a non-empty 1-D sequence; got shape {x.shape}")
    k = np.arange(1, x.size + 1)
    mean = np.cumsum(x) / k
    second = np.cumsum(x * x) / k
    with np.errstate(invalid="ignore", divide="ignore"):
        var = np.maximum(second - mean ** 2, 0.0) * k / (k - 1)
        se = np.sqrt(var / k)
    se[0] = np.nan
    return mean, se


def return_variance(mdp: TabularMDP, policy, gamma) -> np.ndarray:
    """Var[G | s_0 = s] of the discounted return under ``policy``, for every state, exactly.

    With V = V^π, the second moment M(s) = E[G² | s] solves the linear system
    M = b + γ² P_π M with b(s) = Σ_a π(a|s) Σ_s' p(s'|s, a) (r(s, a)² + 2γ r(s, a) V(s'))
    (rewards are deterministic given (s, a)), and Var = M − V². Terminal states
    have variance 0. This sets the standard error √(Var / n) of an n-episode
    Monte Carlo estimate.

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> mdp = hallway(n_tiles=3)
    >>> return_variance(mdp, toward_dock(mdp), 0.9).round(12).tolist()
    [0.0, 0.0, 0.0]
    """
    policy = check_policy(mdp, policy)
    gamma = check_gamma(gamma)
    V = evaluate_exact(mdp, policy, gamma)
    live = ~mdp.terminal
    R = np.where(live[:, None], mdp.R, 0.0)
    next_V = mdp.P @ V                                   # Σ_s' p(s'|s, a) V(s'), shape (S, A)
    b = np.einsum("sa,sa->s", policy, R ** 2 + 2.0 * gamma * R * next_V)
    P_pi = policy_transition(mdp, policy)
    M = np.zeros(mdp.n_states)
    A = np.eye(int(live.sum())) - gamma ** 2 * P_pi[np.ix_(live, live)]
    M[live] = np.linalg.solve(A, b[live])
    return np.maximum(M - V ** 2, 0.0)


def reach_probability(mdp: TabularMDP, policy, start: int, horizon: int) -> float:
    """Exact probability that the robot is on a terminal state after ``horizon`` steps.

    Terminal states are absorbing, so this is also the chance of reaching one
    *within* ``horizon`` steps: Σ over terminal s' of (P_π^H)[start, s'].

    Examples
    --------
    >>> from lecture5.mdp import hallway, lean_toward_dock
    >>> mdp = hallway()
    >>> round(reach_probability(mdp, lean_toward_dock(mdp), start=3, horizon=2), 4)
    0.64
    """
    policy = check_policy(mdp, policy)
    horizon = check_horizon(horizon)
    start = check_state(start, mdp.n_states, "start")
    reach = np.linalg.matrix_power(policy_transition(mdp, policy), horizon)[start]
    return float(reach[mdp.terminal].sum())

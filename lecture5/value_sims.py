"""Computations behind chapters 3–5: partial sums of the return, Monte Carlo value
estimates, and the sweep-by-sweep Bellman backup stepper.

Pure numpy: no matplotlib, no ipywidgets. The plotting modules
(:mod:`lecture5.plotting.returns`, ``.values``, ``.bellman``) draw what these
functions return, and the widgets wire them to sliders and buttons.
"""

from __future__ import annotations

import numpy as np

from ._validate import check_gamma, check_horizon, check_probability
from .evaluation import bellman_backup, evaluate_exact
from .mdp import LEFT, RIGHT, TabularMDP, check_policy
from .returns import discount_weights, rollout

__all__ = ["lean_toward_dock", "partial_sums", "mc_returns", "running_estimate", "return_variance",
           "BackupStepper", "format_q_table"]


def lean_toward_dock(mdp: TabularMDP, p_right: float = 0.8) -> np.ndarray:
    """A stochastic hallway policy: step right with probability ``p_right``, else step left.

    Parameters
    ----------
    mdp : TabularMDP
        A hallway (3 actions: left, stay, right).
    p_right : float in [0, 1]

    Returns
    -------
    ndarray, shape (S, A)
        π(a|s) with π(right|s) = p_right and π(left|s) = 1 − p_right in every state.

    Examples
    --------
    >>> from lecture5.mdp import hallway
    >>> lean_toward_dock(hallway(n_tiles=3), 0.8)[0]
    array([0.2, 0. , 0.8])
    """
    p_right = check_probability(p_right, "p_right")
    if mdp.n_actions != 3:
        raise ValueError(
            f"this policy needs the hallway's 3 actions (left, stay, right); the MDP has {mdp.n_actions}")
    policy = np.zeros((mdp.n_states, mdp.n_actions))
    policy[:, RIGHT] = p_right
    policy[:, LEFT] = 1.0 - p_right
    return policy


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
    P_pi = np.einsum("sa,sat->st", policy, mdp.P)
    M = np.zeros(mdp.n_states)
    A = np.eye(int(live.sum())) - gamma ** 2 * P_pi[np.ix_(live, live)]
    M[live] = np.linalg.solve(A, b[live])
    return np.maximum(M - V ** 2, 0.0)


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


def format_q_table(mdp: TabularMDP, Q, decimals: int = 3) -> str:
    """Q(s, a) as a small text table: one row per non-terminal state, one column per action.

    Examples
    --------
    >>> from lecture5.mdp import hallway
    >>> print(format_q_table(hallway(n_tiles=3), [[0.62, 0.72, 0.8], [0.62, 0.9, 1.0], [0, 0, 0]]))
    state     left   stay  right
    A        0.620  0.720  0.800
    B        0.620  0.900  1.000
    """
    Q = np.asarray(Q, dtype=float)
    if Q.shape != (mdp.n_states, mdp.n_actions):
        raise ValueError(f"Q must have shape (S, A) = {(mdp.n_states, mdp.n_actions)}; got {Q.shape}")
    width = max(6, decimals + 4)
    name_w = max(5, max(len(n) for n in mdp.state_names))
    lines = ["state".ljust(name_w) + "".join(a.rjust(width + 1) for a in mdp.action_names)]
    for s in np.flatnonzero(~mdp.terminal):
        cells = "".join(f"{q:{width + 1}.{decimals}f}" for q in Q[s])
        lines.append(mdp.state_names[s].ljust(name_w) + cells)
    return "\n".join(lines)

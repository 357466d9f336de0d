"""Behavior cloning by least squares, and the lane-keeping expert that provides demonstrations.

Behavior cloning treats expert (state, action) pairs as a labelled data set and
fits a policy by supervised regression. With a linear policy π(s) = φ(s) · w it
is ordinary least squares:

    w* = argmin_w ‖Φ w − a‖²,

where row i of Φ is the feature vector φ(s_i) of demo state i and a_i is the
expert's action there. No reward appears anywhere: BC is not RL.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import check_horizon

__all__ = ["fit_bc", "predict", "lane_features", "LANE_FEATURES", "EXPERT_GAINS",
           "expert_action", "lane_step", "Demos", "expert_demos"]

#: Names of the lane-keeping features φ(s), in column order.
LANE_FEATURES = ("offset", "heading")
#: The expert's steering gains: a = −(k_offset · offset + k_heading · heading) + noise.
EXPERT_GAINS = np.array([-0.5, -1.2])
#: Time step of the lane-keeping dynamics, in seconds.
DT = 0.1


def fit_bc(states, actions) -> np.ndarray:
    """Least-squares behavior cloning: w = argmin_w ‖states @ w − actions‖².

    Solved with :func:`numpy.linalg.lstsq`, which also handles rank-deficient
    features (it returns the minimum-norm solution).

    Parameters
    ----------
    states : array_like, shape (N, d)
        One row of features per demonstrated state.
    actions : array_like, shape (N,) or (N, k)
        The expert's action in each state.

    Returns
    -------
    w : ndarray, shape (d,) or (d, k)

    Examples
    --------
    >>> X = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    >>> fit_bc(X, X @ np.array([2.0, -1.0])).round(6)
    array([ 2., -1.])
    """
    X = np.asarray(states, dtype=float)
    y = np.asarray(actions, dtype=float)
    if X.ndim != 2 or X.shape[0] == 0:
        raise ValueError(f"states must be a 2-D array of shape (N, d) with N >= 1; got shape {X.shape}")
    if y.ndim not in (1, 2) or y.shape[0] != X.shape[0]:
        raise ValueError(
            f"actions must have shape (N,) or (N, k) with N = {X.shape[0]} rows like states; got shape {y.shape}")
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(y))):
        raise ValueError("states and actions must be finite numbers; got NaN or inf")
    w, *_ = np.linalg.lstsq(X, y, rcond=None)
    return w


def predict(states, w) -> np.ndarray:
    """The cloned policy's actions π(s) = states @ w.

    Examples
    --------
    >>> predict([[1.0, 2.0]], np.array([0.5, 0.25]))
    array([1.])
    """
    return np.asarray(states, dtype=float) @ np.asarray(w, dtype=float)


def lane_features(states) -> np.ndarray:
    """Features φ(s) = (offset, heading) of lane-keeping states, shape (N, 2).

    Examples
    --------
    >>> lane_features([[0.1, -0.2]])
    array([[ 0.1, -0.2]])
    """
    S = np.atleast_2d(np.asarray(states, dtype=float))
    if S.shape[-1] != 2:
        raise ValueError(f"lane states must have 2 columns (offset, heading); got shape {S.shape}")
    return S


def expert_action(states, noise: float = 0.0, rng=None) -> np.ndarray:
    """The expert's steering a = φ(s) · EXPERT_GAINS + N(0, noise²).

    Examples
    --------
    >>> expert_action([[1.0, 0.0]])
    array([-0.5])
    """
    a = lane_features(states) @ EXPERT_GAINS
    if noise:
        rng = np.random.default_rng() if rng is None else rng
        a = a + rng.normal(0.0, noise, size=a.shape)
    return a


def lane_step(states, actions) -> np.ndarray:
    """One step of the lane-keeping dynamics.

    offset' = offset + DT · heading, heading' = heading + DT · action.

    Examples
    --------
    >>> lane_step([[0.0, 1.0]], [2.0])
    array([[0.1, 1.2]])
    """
    S = lane_features(states)
    a = np.asarray(actions, dtype=float).reshape(-1)
    return np.column_stack([S[:, 0] + DT * S[:, 1], S[:, 1] + DT * a])


@dataclass(frozen=True)
class Demos:
    """Expert demonstrations: ``states`` (N, 2) of (offset, heading), and ``actions`` (N,)."""

    states: np.ndarray
    actions: np.ndarray

    @property
    def features(self) -> np.ndarray:
        return lane_features(self.states)


def expert_demos(n_episodes: int = 20, horizon: int = 50, start_spread: float = 0.3,
                 noise: float = 0.02, rng=None) -> Demos:
    """Roll out the lane-keeping expert and record its (state, action) pairs.

    Each episode starts at an offset and heading drawn uniformly from
    [−start_spread, start_spread] and follows the expert for ``horizon`` steps.

    Examples
    --------
    >>> demos = expert_demos(n_episodes=2, horizon=5, rng=np.random.default_rng(0))
    >>> demos.states.shape, demos.actions.shape
    ((10, 2), (10,))
    """
    n_episodes = check_horizon(n_episodes, "n_episodes")
    horizon = check_horizon(horizon)
    rng = np.random.default_rng() if rng is None else rng
    s = rng.uniform(-start_spread, start_spread, size=(n_episodes, 2))
    states, actions = [], []
    for _ in range(horizon):
        a = expert_action(s, noise=noise, rng=rng)
        states.append(s)
        actions.append(a)
        s = lane_step(s, a)
    return Demos(np.concatenate(states), np.concatenate(actions))

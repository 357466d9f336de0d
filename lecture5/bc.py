"""Behavior cloning by least squares, and the lane-keeping world whose expert provides demonstrations.

Behavior cloning treats expert (state, action) pairs as a labelled data set and
fits a policy by supervised regression. With a linear policy π(s) = φ(s) · w it
is ordinary least squares:

    w* = argmin_w ‖Φ w − a‖²,

where row i of Φ is the feature vector φ(s_i) of demo state i and a_i is the
expert's action there. No reward appears anywhere: BC is not RL.

The lane-keeping world
----------------------
A car drives along a straight road at ``SPEED`` m/s, seen from above. Its state
is s = (offset, heading): the lateral offset y from the lane centre (m, left is
positive) and the heading θ relative to the road (rad). The action a is the
steering, a yaw rate (rad/s). One step of DT seconds is

    y' = y + DT · SPEED · θ,
    θ' = θ + DT · (a + d(y)),

where d(y) is the yaw the road itself imposes:

    d(y) = CROSSWIND + SHOULDER_PUSH · sign(y) · max(|y| − LANE_HALF_WIDTH, 0).

Inside the paved lane (|y| ≤ LANE_HALF_WIDTH) only a steady crosswind acts. Beyond
it the shoulder slopes down towards the ditch and pushes the car further out, the
harder the further out it is. The expert cancels the whole of d(y) and steers back:

    a* = −K_OFFSET · y − K_HEADING · θ − d(y).

In the lane that is linear in φ(s) = (offset, heading, 1), with weights
``EXPERT_GAINS`` (the bias cancels the crosswind). The shoulder term appears only
off the lane, so demonstrations that stay in the lane never reveal it: that is
what makes the cloned policy fall off the road in :mod:`lecture5.cliffwalk`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import check_horizon, check_probability

__all__ = ["fit_bc", "predict", "lane_features", "LANE_FEATURES", "EXPERT_GAINS",
           "expert_action", "road_yaw", "lane_step", "Demos", "expert_demos", "off_lane_states",
           "DT", "SPEED", "LANE_HALF_WIDTH", "CROSSWIND", "SHOULDER_PUSH", "K_OFFSET", "K_HEADING"]

#: Names of the lane-keeping features φ(s), in column order.
LANE_FEATURES = ("offset", "heading", "bias")
#: Time step of the lane-keeping dynamics, in seconds.
DT = 0.1
#: Forward speed of the car, in m/s (so one step covers 1 m of road).
SPEED = 10.0
#: Half-width of the paved lane, in m; the shoulder's outward push starts beyond it.
LANE_HALF_WIDTH = 0.5
#: Steady yaw imposed by a crosswind from the right, in rad/s.
CROSSWIND = 0.3
#: Extra outward yaw per metre beyond the lane edge, in rad/s per m.
SHOULDER_PUSH = 3.0
#: The expert's feedback gains on offset (rad/s per m) and heading (1/s).
K_OFFSET = 0.4
K_HEADING = 2.8
#: The expert's weights on φ(s) = (offset, heading, 1) inside the lane.
EXPERT_GAINS = np.array([-K_OFFSET, -K_HEADING, -CROSSWIND])


def fit_bc(states, actions) -> np.ndarray:
    """Least-squares behavior cloning: w = argmin_w ‖states @ w − actions‖².

    Solved with :func:`numpy.linalg.lstsq`, which also handles rank-deficient
    features (it returns the minimum-norm solution).

    Parameters
    ----------
    states : array_like, shape (N, d)
        One row of features φ(s_i) per demonstrated state.
    actions : array_like, shape (N,) or (N, k)
        The expert's action in each state.

    Returns
    -------
    w : ndarray, shape (d,) or (d, k)

    Raises
    ------
    ValueError
        If ``states`` is not a non-empty 2-D array, if ``actions`` has another
        number of rows, or if either holds NaN or inf.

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
    """The cloned policy's actions π(s) = states @ w, for feature rows ``states``.

    Raises
    ------
    ValueError
        If the number of feature columns does not match the length of ``w``.

    Examples
    --------
    >>> predict([[1.0, 2.0]], np.array([0.5, 0.25]))
    array([1.])
    """
    X = np.atleast_2d(np.asarray(states, dtype=float))
    w = np.asarray(w, dtype=float)
    if X.shape[-1] != w.shape[0]:
        raise ValueError(f"states have {X.shape[-1]} feature columns but w has {w.shape[0]} weights; "
                         "build the features with the same function used for the fit")
    return X @ w


def _lane_states(states) -> np.ndarray:
    S = np.atleast_2d(np.asarray(states, dtype=float))
    if S.ndim != 2 or S.shape[-1] != 2:
        raise ValueError(f"lane states must have shape (N, 2) with columns (offset, heading); got shape {S.shape}")
    return S


def lane_features(states) -> np.ndarray:
    """Features φ(s) = (offset, heading, 1) of lane-keeping states, shape (N, 3).

    The constant column lets a linear policy hold a steady counter-steer
    against the crosswind.

    Examples
    --------
    >>> lane_features([[0.1, -0.2]])
    array([[ 0.1, -0.2,  1. ]])
    """
    S = _lane_states(states)
    return np.column_stack([S, np.ones(S.shape[0])])


def road_yaw(offsets) -> np.ndarray:
    """The yaw rate d(y) the road imposes at lateral offset y, in rad/s.

    d(y) = CROSSWIND + SHOULDER_PUSH · sign(y) · max(|y| − LANE_HALF_WIDTH, 0).

    Examples
    --------
    >>> road_yaw([0.0, 0.5, 1.0, -1.0])
    array([ 0.3,  0.3,  1.8, -1.2])
    """
    y = np.asarray(offsets, dtype=float)
    return CROSSWIND + SHOULDER_PUSH * np.sign(y) * np.maximum(np.abs(y) - LANE_HALF_WIDTH, 0.0)


def expert_action(states, noise: float = 0.0, rng=None) -> np.ndarray:
    """The expert's steering a* = −K_OFFSET·y − K_HEADING·θ − d(y), plus N(0, noise²).

    Inside the lane this equals φ(s) · EXPERT_GAINS; off the lane the expert also
    cancels the shoulder's push, which a linear function of φ(s) cannot express.

    Parameters
    ----------
    states : array_like, shape (N, 2)
        Rows of (offset in m, heading in rad).
    noise : float
        Standard deviation of Gaussian noise on the action, in rad/s (a human's wobble).
    rng : numpy.random.Generator, optional
        Used only when ``noise > 0``.

    Examples
    --------
    >>> expert_action([[0.0, 0.0], [1.0, 0.0]])
    array([-0.3, -2.2])
    """
    S = _lane_states(states)
    a = -K_OFFSET * S[:, 0] - K_HEADING * S[:, 1] - road_yaw(S[:, 0])
    if noise < 0:
        raise ValueError(f"noise must be a standard deviation >= 0; got {noise!r}")
    if noise:
        rng = np.random.default_rng() if rng is None else rng
        a = a + rng.normal(0.0, noise, size=a.shape)
    return a


def lane_step(states, actions) -> np.ndarray:
    """One step of the lane-keeping dynamics.

    y' = y + DT · SPEED · θ,  θ' = θ + DT · (a + d(y)).

    Parameters
    ----------
    states : array_like, shape (N, 2)
    actions : array_like, shape (N,)
        Steering yaw rates in rad/s.

    Examples
    --------
    >>> lane_step([[0.0, 0.1]], [-0.3])
    array([[0.1, 0.1]])
    """
    S = _lane_states(states)
    a = np.asarray(actions, dtype=float).reshape(-1)
    if a.shape[0] != S.shape[0]:
        raise ValueError(f"need one action per state: {S.shape[0]} states but {a.shape[0]} actions")
    y, theta = S[:, 0], S[:, 1]
    return np.column_stack([y + DT * SPEED * theta, theta + DT * (a + road_yaw(y))])


@dataclass(frozen=True)
class Demos:
    """Expert demonstrations: ``states`` (N, 2) of (offset, heading), and ``actions`` (N,)."""

    states: np.ndarray
    actions: np.ndarray

    @property
    def features(self) -> np.ndarray:
        """φ(s) for every demonstrated state, shape (N, 3)."""
        return lane_features(self.states)

    @property
    def offsets(self) -> np.ndarray:
        """The demonstrated lateral offsets, in m."""
        return self.states[:, 0]

    def __len__(self) -> int:
        return int(self.actions.shape[0])

    def within(self, half_width: float = LANE_HALF_WIDTH) -> "Demos":
        """Only the pairs whose offset satisfies |y| ≤ ``half_width`` (m).

        Examples
        --------
        >>> d = Demos(np.array([[0.1, 0.0], [0.9, 0.0]]), np.array([1.0, 2.0]))
        >>> len(d.within(0.5))
        1
        """
        keep = np.abs(self.states[:, 0]) <= half_width
        return Demos(self.states[keep], self.actions[keep])


def expert_demos(n_episodes: int = 20, horizon: int = 60, start_spread: float = 0.45,
                 noise: float = 0.01, kick_prob: float = 0.0, kick_size: float = 2.0,
                 rng=None) -> Demos:
    """Roll out the lane-keeping expert and record its (state, action) pairs.

    Each episode starts at an offset drawn uniformly from [−start_spread,
    start_spread] m, a heading from [−0.05, 0.05] rad, and follows the expert for
    ``horizon`` steps. With ``kick_prob > 0`` the demonstrations include mistakes
    and their corrections: at each step, with that probability, the *executed*
    steering gets a kick of ±``kick_size`` rad/s, while the *recorded* label stays
    the expert's own corrective action (noise injection into the demonstrator, as
    in DART, Laskey et al. 2017).

    Parameters
    ----------
    n_episodes, horizon : int >= 1
    start_spread : float >= 0, in m
    noise : float >= 0
        Standard deviation of the expert's action noise, in rad/s.
    kick_prob : float in [0, 1]
        Per-step probability of a kick while demonstrating.
    kick_size : float >= 0, in rad/s
    rng : numpy.random.Generator, optional

    Examples
    --------
    >>> demos = expert_demos(n_episodes=2, horizon=5, rng=np.random.default_rng(0))
    >>> demos.states.shape, demos.actions.shape
    ((10, 2), (10,))
    """
    n_episodes = check_horizon(n_episodes, "n_episodes")
    horizon = check_horizon(horizon)
    kick_prob = check_probability(kick_prob, "kick_prob")
    if start_spread < 0 or kick_size < 0:
        raise ValueError(f"start_spread and kick_size must be >= 0; got {start_spread!r} and {kick_size!r}")
    rng = np.random.default_rng() if rng is None else rng
    s = np.column_stack([rng.uniform(-start_spread, start_spread, n_episodes),
                         rng.uniform(-0.05, 0.05, n_episodes)])
    states, actions = [], []
    for _ in range(horizon):
        a = expert_action(s, noise=noise, rng=rng)
        states.append(s)
        actions.append(a)
        executed = a
        if kick_prob:
            kicked = rng.random(n_episodes) < kick_prob
            executed = a + np.where(kicked, rng.choice([-kick_size, kick_size], n_episodes), 0.0)
        s = lane_step(s, executed)
    return Demos(np.concatenate(states), np.concatenate(actions))


def off_lane_states(n: int = 10, start: float = 0.6, stop: float = 1.5) -> np.ndarray:
    """Held-out test states beyond the lane edge: offsets from ``start`` to ``stop`` m, heading 0.

    No clean demonstration visits them; they are where a cloned policy ends up
    after a few mistakes.

    Examples
    --------
    >>> off_lane_states(3)
    array([[0.6 , 0.  ],
           [1.05, 0.  ],
           [1.5 , 0.  ]])
    """
    n = check_horizon(n, "n")
    return np.column_stack([np.linspace(start, stop, n), np.zeros(n)])

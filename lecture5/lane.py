"""The lane-keeping world: dynamics, the expert and its demonstrations, the band, and the lane's policies.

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
what makes the cloned policy fall off the road in chapter 7's closed loop.

The dynamics are written once (:func:`lane_step`, and :func:`lane_advance`, its
arithmetic on offset and heading arrays). Every driver of the road is one
:class:`LanePolicy`: the expert, a linear clone from its weights, or any rule on
states. The road's edge ``CLIFF_OFFSET`` and the length ``HORIZON`` of one drive
belong to the world too.

What is not here: the steering kicks, the closed loop that drives policies
under them (one batched rollout), the cliff walk's two clones (``make_world``)
and its episodes live in :mod:`lecture5.cliffwalk`, chapter 7's idea; DAgger
and chapter 9's measurement in :mod:`lecture5.dagger`. This module builds only
on :mod:`lecture5.cloning` (the features φ(s)).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import cloning
from ._validate import check_horizon, check_probability, lane_states

__all__ = ["LINEAR_EXPERT_GAINS", "linear_expert_action", "EXPERT_GAINS", "expert_action", "lane_rule", "road_yaw", "lane_step", "lane_advance", "lane_states",
           "Demos", "expert_demos", "off_lane_states", "DEMO_SEED", "demo_data", "demonstrated_band", "check_band",
           "LanePolicy", "DT", "SPEED", "LANE_HALF_WIDTH", "CROSSWIND", "SHOULDER_PUSH", "K_OFFSET", "K_HEADING",
           "CLIFF_OFFSET", "HORIZON"]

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

#: Seed of the demonstrations used in chapter 6 (and by the cliff walk of chapter 7).
DEMO_SEED = 0

#: Lateral offset beyond which the car has left the road, in m; it then stays there.
CLIFF_OFFSET = 2.0
#: Steps in one episode of the cliff walk (one step is 1 m of road).
HORIZON = 200


def road_yaw(offsets) -> np.ndarray:
    """The yaw rate d(y) the road imposes at lateral offset y, in rad/s.

    d(y) = CROSSWIND + SHOULDER_PUSH · sign(y) · max(|y| − LANE_HALF_WIDTH, 0).

    Examples
    --------
    >>> road_yaw([0.0, 0.5, 1.0, -1.0])
    array([ 0.3,  0.3,  1.8, -1.2])
    """
    return _road_yaw(np.asarray(offsets, dtype=float))


def _road_yaw(y):
    """d(y) for a Python float or an array: the same arithmetic, bit for bit, in both cases.

    sign(y) · max(|y| − LANE_HALF_WIDTH, 0) is computed as y − clip(y, −LANE_HALF_WIDTH,
    LANE_HALF_WIDTH): exactly y − w beyond the right edge, y + w beyond the left one,
    0 inside, with one min and one max (of floats, or elementwise of arrays).
    """
    if isinstance(y, float):
        over = y - min(max(y, -LANE_HALF_WIDTH), LANE_HALF_WIDTH)
    else:
        over = y - np.minimum(np.maximum(y, -LANE_HALF_WIDTH), LANE_HALF_WIDTH)
    return CROSSWIND + SHOULDER_PUSH * over


def lane_advance(offsets, headings, steering) -> tuple:
    """One step of the dynamics on offset and heading arrays (or floats), without any checks.

    y' = y + DT · SPEED · θ,  θ' = θ + DT · (a + d(y)): the arithmetic of :func:`lane_step`,
    which the closed loop of :mod:`lecture5.cliffwalk` runs on all its episodes at once.

    Examples
    --------
    >>> lane_advance(np.array([0.0]), np.array([0.1]), np.array([-0.3]))
    (array([0.1]), array([0.1]))
    """
    return offsets + DT * SPEED * headings, headings + DT * (steering + _road_yaw(offsets))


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
    expert : callable, optional
        Another demonstrator, mapping states (N, 2) to actions (N,) (for example
        :func:`linear_expert_action`); its actions get the same noise. By default
        the lane-keeping expert, :func:`expert_action`.
        Used only when ``noise > 0``.

    Examples
    --------
    >>> expert_action([[0.0, 0.0], [1.0, 0.0]])
    array([-0.3, -2.2])
    """
    S = lane_states(states)
    a = _EXPERT.steer(S[:, 0], S[:, 1])
    if noise < 0:
        raise ValueError(f"noise must be a standard deviation >= 0; got {noise!r}")
    if noise:
        rng = np.random.default_rng() if rng is None else rng
        a = a + rng.normal(0.0, noise, size=a.shape)
    return a


def lane_rule(states) -> np.ndarray:
    """The expert's in-lane rule φ(s) · EXPERT_GAINS applied everywhere: an expert blind to the shoulder.

    It equals :func:`expert_action` inside the lane and under-steers beyond it;
    chapter 9's checks hand it to a DAgger round as another expert to ask.

    Examples
    --------
    >>> lane_rule([[0.0, 0.0], [1.0, 0.0]])
    array([-0.3, -0.7])
    """
    return cloning.lane_features(states) @ EXPERT_GAINS


#: A linear driver that keeps the car on the road: the expert's offset gain plus the shoulder's push
#: (so it out-steers the shoulder everywhere), twice the expert's heading gain (so that stiffer rule
#: does not oscillate), and the crosswind's bias. Chapter 9 swaps it in for the expert.
LINEAR_EXPERT_GAINS = np.array([-(K_OFFSET + SHOULDER_PUSH), -2.0 * K_HEADING, -CROSSWIND])


def linear_expert_action(states) -> np.ndarray:
    """A linear expert, φ(s) · LINEAR_EXPERT_GAINS everywhere: an expert without a kink at the lane edge.

    Unlike :func:`expert_action` it is exactly linear in φ(s) = (offset, heading, 1),
    so a linear clone can copy it everywhere; chapter 9 uses it to measure how
    much of the clone's failure is the kink.

    Examples
    --------
    >>> linear_expert_action([[0.0, 0.0], [1.0, 0.0]])
    array([-0.3, -3.7])
    """
    return cloning.lane_features(states) @ LINEAR_EXPERT_GAINS


def lane_step(states, actions) -> np.ndarray:
    """One step of the lane-keeping dynamics.

    y' = y + DT · SPEED · θ,  θ' = θ + DT · (a + d(y)).

    This is the world's one step function: the expert's demonstrations and the
    closed loop (through :func:`lane_advance`) all use its arithmetic.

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
    S = lane_states(states)
    a = np.asarray(actions, dtype=float).reshape(-1)
    if a.shape[0] != S.shape[0]:
        raise ValueError(f"need one action per state: {S.shape[0]} states but {a.shape[0]} actions")
    return np.column_stack(lane_advance(S[:, 0], S[:, 1], a))


@dataclass(frozen=True)
class Demos:
    """Expert demonstrations: ``states`` (N, 2) of (offset, heading), and ``actions`` (N,)."""

    states: np.ndarray
    actions: np.ndarray

    @property
    def features(self) -> np.ndarray:
        """φ(s) for every demonstrated state, shape (N, 3)."""
        return cloning.lane_features(self.states)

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
                 rng=None, expert=None) -> Demos:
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
        if expert is None:
            a = expert_action(s, noise=noise, rng=rng)
        else:
            a = np.asarray(expert(s), dtype=float).reshape(-1)
            if noise:
                a = a + rng.normal(0.0, noise, size=a.shape)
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


def demo_data() -> Demos:
    """The chapter's demonstrations: ``expert_demos(rng=np.random.default_rng(DEMO_SEED))``.

    Examples
    --------
    >>> len(demo_data())
    1200
    """
    return expert_demos(rng=np.random.default_rng(DEMO_SEED))


def demonstrated_band(demos: Demos) -> tuple:
    """(lowest, highest) demonstrated offset in m: the band of states the clone was trained on.

    Examples
    --------
    >>> demonstrated_band(Demos(np.array([[-0.2, 0.0], [0.3, 0.1]]), np.zeros(2)))
    (-0.2, 0.3)
    """
    y = np.asarray(demos.states, dtype=float)[:, 0]
    if y.size == 0:
        raise ValueError("demos must hold at least one state to define a band; got none")
    return float(y.min()), float(y.max())


def check_band(band) -> tuple:
    """``band`` as (low, high) floats with low ≤ high, or ``ValueError``.

    Examples
    --------
    >>> check_band([-0.5, 0.5])
    (-0.5, 0.5)
    """
    low, high = (float(b) for b in band)
    if not low <= high:
        raise ValueError(f"band must be (low, high) with low <= high; got {band!r}")
    return low, high


# -- the lane's one policy type -----------------------------------------------------------

@dataclass(frozen=True)
class LanePolicy:
    """A driver of the lane world: its steering π(s) in rad/s at s = (offset y, heading θ).

    Either affine in φ(s) = (offset, heading, 1), with the road's yaw optionally cancelled,

        π(s) = w₀ · y + w₁ · θ + w₂ − c · d(y),   c = 1 for the expert, 0 for a clone,

    or any ``rule`` mapping states (N, 2) to actions (N,). Build one with
    :meth:`expert`, :meth:`linear` (a clone's weights) or :meth:`from_rule`; the closed
    loop (:func:`lecture5.cliffwalk.rollout_offsets`) takes nothing else.

    Attributes
    ----------
    weights : tuple of 3 floats
        w on (offset, heading, 1); unused by a rule.
    cancels_road : bool
        Subtract d(y), as the expert does (a* = −K_OFFSET·y − K_HEADING·θ − d(y)).
    rule : callable or None
        States (N, 2) → actions (N,), for a driver that is not affine.
    name : str

    Examples
    --------
    >>> LanePolicy.expert()([[0.0, 0.0], [1.0, 0.0]])
    array([-0.3, -2.2])
    >>> LanePolicy.linear(EXPERT_GAINS)([[1.0, 0.0]])
    array([-0.7])
    """

    weights: tuple = (0.0, 0.0, 0.0)
    cancels_road: bool = False
    rule: Callable | None = None
    name: str = "policy"

    def __post_init__(self):
        if self.rule is not None and not callable(self.rule):
            raise ValueError(f"rule must be a callable on states (N, 2); got {type(self.rule).__name__}")
        w = np.asarray(self.weights, dtype=float)
        if w.shape != (3,) or not np.all(np.isfinite(w)):
            raise ValueError(f"a linear clone needs 3 finite weights on (offset, heading, 1); got shape {w.shape}")
        object.__setattr__(self, "weights", tuple(float(v) for v in w))

    @classmethod
    def expert(cls) -> "LanePolicy":
        """The expert: w = (−K_OFFSET, −K_HEADING, 0) and the road's yaw cancelled."""
        return cls(weights=(-K_OFFSET, -K_HEADING, 0.0), cancels_road=True, name="expert")

    @classmethod
    def linear(cls, weights, name: str = "linear clone") -> "LanePolicy":
        """A linear clone π(s) = φ(s) · w, from its weights w (3,) on (offset, heading, 1)."""
        return cls(weights=weights, name=name)

    @classmethod
    def from_rule(cls, rule, name: str = "rule") -> "LanePolicy":
        """Any steering rule: ``rule(states)`` maps rows of (offset, heading) to actions."""
        if not callable(rule):
            raise ValueError(f"rule must be a callable on states (N, 2); got {type(rule).__name__}")
        return cls(rule=rule, name=name)

    def steer(self, offsets, headings):
        """π at each (offset, heading) pair of two equal-length arrays (or two floats)."""
        if self.rule is not None:
            return np.asarray(self.rule(np.column_stack([offsets, headings])), dtype=float).reshape(-1)
        w0, w1, w2 = self.weights
        a = w0 * offsets + w1 * headings + w2
        return a - _road_yaw(offsets) if self.cancels_road else a

    def __call__(self, states) -> np.ndarray:
        """π(s) for rows of (offset, heading), shape (N,)."""
        S = lane_states(states)
        return self.steer(S[:, 0], S[:, 1])


_EXPERT = LanePolicy.expert()

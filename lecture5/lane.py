"""The lane-keeping world: dynamics, the expert and its demonstrations, and chapter 7's closed loop.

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
what makes the cloned policy fall off the road in the closed loop below.

The dynamics are written once, in :func:`lane_step` (its arithmetic works on
Python floats and on arrays alike): the expert's demonstrations, the vectorized
closed loop and the fast single-episode loop all step through it.

The closed loop (chapter 7)
---------------------------
Simulation 5, the cliff walk, is a cloned policy driving itself off the states it was trained on.

Nothing here is scripted. The cloned policy is fit by :func:`lecture5.cloning.fit_bc`
on expert demonstrations restricted to the lane (the band of demonstrated
states), then run in closed loop in this lane-keeping world:

    s_{t+1} = lane_step(s_t, π(s_t) + k_t),

where k_t is a steering kick of ±KICK_SIZE rad/s that happens with probability ε
at each step (the clone's per-step mistake). In the lane the clone is as good as
the expert. A few kicks in the same direction push it out of the band; there the
shoulder pushes outwards, the expert would cancel that push, but the clone never
saw it in its data and under-corrects, so it drifts until it leaves the road
(|offset| > CLIFF_OFFSET). This is the closed loop breaking the i.i.d. assumption:
the policy's own actions choose the states it is tested on (Ross & Bagnell 2010).

Demonstrations that include mistakes and their corrections
(:func:`expert_demos` with ``kick_prob > 0``) show the clone what
to do off the band, and the same linear clone then stays in the band longer at
the same ε and the same kicks (:func:`compare_recovery`).

All random draws go through an explicit ``numpy.random.Generator``; the kicks of
one seed are shared by every ε (common random numbers), so raising ε only adds
kicks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import cloning
from ._validate import check_count, check_epsilon, check_horizon, check_probability, lane_states

__all__ = ["EXPERT_GAINS", "expert_action", "lane_rule", "LINEAR_EXPERT_GAINS", "linear_expert_action",
           "MISTAKE_TOL", "mistake_rate", "ExpertSwap", "swap_in_linear_expert", "road_yaw", "lane_step", "lane_states", "Demos", "expert_demos",
           "off_lane_states", "DEMO_SEED", "demo_data",
           "DT", "SPEED", "LANE_HALF_WIDTH", "CROSSWIND", "SHOULDER_PUSH", "K_OFFSET", "K_HEADING",
           "KICK_SIZE", "CLIFF_OFFSET", "HORIZON", "CliffWalkWorld", "make_world", "demonstrated_band",
           "kick_schedule", "rollout_offsets", "Episode", "run_episode", "fraction_outside",
           "steps_in_band", "policy_episode", "RecoveryComparison", "compare_recovery",
           "DAGGER_EPISODES", "DAGGER_ROUNDS", "DAGGER_HORIZONS", "steered_from", "dagger_round", "DaggerRun", "dagger", "shoulder_gaps",
           "rollout_many", "LEARNER_LABELS", "learner_label", "LearnerCosts", "learner_costs", "compare_learners"]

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

#: Size of one steering mistake, in rad/s (applied for one step of DT).
KICK_SIZE = 1.5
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


def _expert(y, theta):
    """a* = −K_OFFSET·y − K_HEADING·θ − d(y), for floats or arrays."""
    return -K_OFFSET * y - K_HEADING * theta - _road_yaw(y)


def _advance(y, theta, steering):
    """One step of the dynamics on offsets and headings (floats or arrays); see :func:`lane_step`."""
    return y + DT * SPEED * theta, theta + DT * (steering + _road_yaw(y))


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
    S = lane_states(states)
    a = _expert(S[:, 0], S[:, 1])
    if noise < 0:
        raise ValueError(f"noise must be a standard deviation >= 0; got {noise!r}")
    if noise:
        rng = np.random.default_rng() if rng is None else rng
        a = a + rng.normal(0.0, noise, size=a.shape)
    return a


def lane_rule(states) -> np.ndarray:
    """The expert's in-lane rule φ(s) · EXPERT_GAINS applied everywhere: an expert blind to the shoulder.

    It equals :func:`expert_action` inside the lane and under-steers beyond it;
    chapter 10's checks hand it to a DAgger round as another expert to ask.

    Examples
    --------
    >>> lane_rule([[0.0, 0.0], [1.0, 0.0]])
    array([-0.3, -0.7])
    """
    return cloning.lane_features(states) @ EXPERT_GAINS


#: A linear driver that keeps the car on the road: the expert's offset gain plus the shoulder's push
#: (so it out-steers the shoulder everywhere), twice the expert's heading gain (so that stiffer rule
#: does not oscillate), and the crosswind's bias. Chapter 10 swaps it in for the expert.
LINEAR_EXPERT_GAINS = np.array([-(K_OFFSET + SHOULDER_PUSH), -2.0 * K_HEADING, -CROSSWIND])


def linear_expert_action(states) -> np.ndarray:
    """A linear expert, φ(s) · LINEAR_EXPERT_GAINS everywhere: an expert without a kink at the lane edge.

    Unlike :func:`expert_action` it is exactly linear in φ(s) = (offset, heading, 1),
    so a linear clone can copy it everywhere; chapter 10 uses it to measure how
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
    closed loop (batched or one episode on Python floats) all use its arithmetic.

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
    return np.column_stack(_advance(S[:, 0], S[:, 1], a))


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
    expert : callable, optional
        Another demonstrator, mapping states (N, 2) to actions (N,) (for example
        :func:`linear_expert_action`); its actions get the same noise. By default
        the lane-keeping expert, :func:`expert_action`.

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


# -- the closed loop of chapter 7 (the cliff walk) ---------------------------------------

@dataclass(frozen=True)
class CliffWalkWorld:
    """The two clones of the cliff walk and the data they were fit on.

    Attributes
    ----------
    demos : Demos
        Clean expert demonstrations, restricted to the lane.
    recovery_demos : Demos
        Demonstrations in which the expert was kicked and corrected itself.
    w_clone, w_recovery : ndarray, shape (3,)
        Least-squares clones on φ(s) = (offset, heading, 1), fit on each data set.
    band : (float, float)
        The lowest and highest demonstrated offset of ``demos``, in m.
    """

    demos: Demos
    recovery_demos: Demos
    w_clone: np.ndarray
    w_recovery: np.ndarray
    band: tuple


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


def make_world(seed: int = 0, n_episodes: int = 20, horizon: int = 60) -> CliffWalkWorld:
    """Collect both sets of demonstrations and fit both clones (a few ms).

    The clean clone is fit with :func:`~lecture5.cloning.fit_bc` on expert demos
    restricted to the lane (|y| ≤ LANE_HALF_WIDTH); the recovery clone on demos
    whose executed steering was kicked with probability 0.1 per step.

    Examples
    --------
    >>> world = make_world(seed=0)
    >>> bool(world.band[1] <= LANE_HALF_WIDTH)
    True
    """
    rng = np.random.default_rng(seed)
    demos = expert_demos(n_episodes, horizon, rng=rng).within(LANE_HALF_WIDTH)
    recovery = expert_demos(n_episodes, horizon, kick_prob=0.1, rng=rng)
    return CliffWalkWorld(demos=demos, recovery_demos=recovery,
                          w_clone=cloning.fit_bc(demos.features, demos.actions),
                          w_recovery=cloning.fit_bc(recovery.features, recovery.actions),
                          band=demonstrated_band(demos))


def kick_schedule(epsilon, horizon: int = HORIZON, n_episodes: int | None = None, rng=None) -> np.ndarray:
    """The steering kicks k_t: ±KICK_SIZE with probability ε per step, else 0 (rad/s).

    One uniform number and one sign are drawn per step whatever ε is, so for a
    given generator state a larger ε keeps every kick of a smaller one and adds more.

    Returns
    -------
    ndarray, shape (horizon,) or (n_episodes, horizon)

    Examples
    --------
    >>> k = kick_schedule(0.1, 1000, rng=np.random.default_rng(0))
    >>> sorted(set(np.abs(k).tolist())), bool(0.05 < np.mean(k != 0) < 0.15)
    ([0.0, 1.5], True)
    """
    epsilon = check_epsilon(epsilon)
    horizon = check_horizon(horizon)
    shape = (horizon,) if n_episodes is None else (check_horizon(n_episodes, "n_episodes"), horizon)
    rng = np.random.default_rng() if rng is None else rng
    u = rng.random(shape)
    signs = np.where(rng.random(shape) < 0.5, -1.0, 1.0)
    return np.where(u < epsilon, signs * KICK_SIZE, 0.0)


def _policy_fn(policy):
    """(callable on states (N, 2), linear weights or None, is_expert)."""
    if isinstance(policy, str):
        if policy != "expert":
            raise ValueError(f"policy must be a weight vector, a callable or 'expert'; got {policy!r}")
        return expert_action, None, True
    if callable(policy):
        return policy, None, False
    w = np.asarray(policy, dtype=float)
    if w.shape != (3,):
        raise ValueError(f"a linear clone needs 3 weights on (offset, heading, 1); got shape {w.shape}")
    return (lambda S: cloning.lane_features(S) @ w), w, False


def _steering_fn(policy):
    """The policy as a function of (offsets, headings) arrays, for the batched loop.

    A linear clone and the expert are evaluated with the same arithmetic as the
    single-episode loop (no stacking of states at every step); any other callable
    gets the states stacked as rows of (offset, heading).
    """
    pi, w, is_expert = _policy_fn(policy)
    if is_expert:
        return _expert
    if w is not None:
        w0, w1, w2 = (float(v) for v in w)
        return lambda y, th: w0 * y + w1 * th + w2
    return lambda y, th: pi(np.column_stack([y, th]))


def rollout_offsets(policy, kicks, start=(0.0, 0.0)) -> tuple:
    """Run ``policy`` in closed loop under ``kicks``; return offsets and headings.

    s_{t+1} = lane_step(s_t, π(s_t) + k_t); once |offset| > CLIFF_OFFSET the car
    has left the road and its state stays frozen for the rest of the episode.
    Both loops, the batched one and the one on Python floats for a single
    episode (so that a 200-step episode takes well under a millisecond), step
    with the arithmetic of :func:`lane_step`.

    Parameters
    ----------
    policy : ndarray of shape (3,) (a linear clone's weights), a callable
        mapping states (N, 2) to actions (N,), or ``"expert"``.
    kicks : array_like, shape (H,) or (n, H)
    start : (offset, heading)

    Returns
    -------
    offsets, headings : ndarray, shape (H + 1,) or (n, H + 1)

    Examples
    --------
    >>> y, th = rollout_offsets("expert", np.zeros(5))
    >>> y.shape, bool(np.all(np.abs(y) < 1e-12))
    ((6,), True)
    """
    _, w, is_expert = _policy_fn(policy)
    k = np.asarray(kicks, dtype=float)
    single = k.ndim == 1
    k = np.atleast_2d(k)
    if k.ndim != 2:
        raise ValueError(f"kicks must have shape (H,) or (n, H); got shape {np.shape(kicks)}")
    n, horizon = k.shape
    y0, th0 = (float(v) for v in np.asarray(start, dtype=float).reshape(2))
    ys = np.empty((n, horizon + 1))
    ths = np.empty((n, horizon + 1))
    ys[:, 0], ths[:, 0] = y0, th0
    if n == 1 and (w is not None or is_expert):
        ys[0], ths[0] = _rollout_scalar(w, k[0].tolist(), y0, th0)
    else:
        _rollout_batch(_steering_fn(policy), k, ys, ths)
    if single:
        return ys[0], ths[0]
    return ys, ths


def _rollout_batch(steer, kicks, ys, ths):
    """Fill ys[:, 1:], ths[:, 1:] by stepping all episodes at once; a crashed car stays frozen.

    ``steer(offsets, headings)`` gives the policy's steering for every episode.
    """
    y, th = ys[:, 0].copy(), ths[:, 0].copy()
    on_road = np.abs(y) <= CLIFF_OFFSET
    horizon = kicks.shape[1]
    by_step = np.ascontiguousarray(kicks.T)            # time-major: each step reads and writes one row
    Y, TH = np.empty((horizon, y.size)), np.empty((horizon, y.size))
    for t in range(horizon):
        y_next, th_next = _advance(y, th, steer(y, th) + by_step[t])
        np.copyto(y, y_next, where=on_road)            # a car off the road stays where it left it
        np.copyto(th, th_next, where=on_road)
        on_road &= np.abs(y) <= CLIFF_OFFSET
        Y[t], TH[t] = y, th
    ys[:, 1:], ths[:, 1:] = Y.T, TH.T


def _rollout_scalar(w, kicks, y, th):
    """The same loop on Python floats, for one episode of a linear clone (w) or of the expert (w None)."""
    w0, w1, w2 = (float(v) for v in w) if w is not None else (0.0, 0.0, 0.0)
    ys, ths = [y], [th]
    on_road = abs(y) <= CLIFF_OFFSET
    for kick in kicks:
        if on_road:
            a = _expert(y, th) if w is None else w0 * y + w1 * th + w2
            y, th = _advance(y, th, a + kick)
            on_road = abs(y) <= CLIFF_OFFSET
        ys.append(y)
        ths.append(th)
    return ys, ths


def _check_band(band):
    low, high = (float(b) for b in band)
    if not low <= high:
        raise ValueError(f"band must be (low, high) with low <= high; got {band!r}")
    return low, high


def fraction_outside(offsets, band) -> float:
    """Fraction of the given offsets that lie outside the band [low, high] (edges count as inside).

    Examples
    --------
    >>> fraction_outside([0.0, 0.6, -0.5, 0.2], (-0.5, 0.5))
    0.25
    """
    low, high = _check_band(band)
    y = np.asarray(offsets, dtype=float).ravel()
    if y.size == 0:
        raise ValueError("offsets must hold at least one value; got none")
    return float(np.mean((y < low) | (y > high)))


def steps_in_band(offsets, band) -> np.ndarray:
    """Number of steps t = 1..H whose offset lies in the band, per episode.

    Parameters
    ----------
    offsets : array_like, shape (H + 1,) or (n, H + 1), as from :func:`rollout_offsets`

    Examples
    --------
    >>> int(steps_in_band([0.0, 0.1, 0.7, 0.2], (-0.5, 0.5)))
    2
    """
    low, high = _check_band(band)
    y = np.asarray(offsets, dtype=float)[..., 1:]
    return ((y >= low) & (y <= high)).sum(axis=-1)


@dataclass(frozen=True)
class Episode:
    """One cliff-walk episode of one policy, as drawn by Simulation 5.

    ``offsets``/``headings`` hold s_0..s_H; ``kicks`` the H kicks (rad/s);
    ``distance`` the metres of road at each state; ``band`` the demonstrated band.
    """

    offsets: np.ndarray
    headings: np.ndarray
    kicks: np.ndarray
    band: tuple

    @property
    def distance(self) -> np.ndarray:
        """Distance along the road at s_0..s_H, in m."""
        return np.arange(self.offsets.size) * DT * SPEED

    @property
    def outside(self) -> np.ndarray:
        """Boolean mask over s_0..s_H: True where the offset is outside the band."""
        low, high = self.band
        return (self.offsets < low) | (self.offsets > high)

    @property
    def first_exit(self):
        """First step at which the car is outside the band, or ``None`` if it never leaves."""
        idx = np.flatnonzero(self.outside)
        return int(idx[0]) if idx.size else None

    @property
    def fell_off(self):
        """First step at which the car has left the road, or ``None``."""
        idx = np.flatnonzero(np.abs(self.offsets) > CLIFF_OFFSET)
        return int(idx[0]) if idx.size else None

    @property
    def steps_in_band(self) -> int:
        return int(steps_in_band(self.offsets, self.band))

    @property
    def fraction_outside(self) -> float:
        """Fraction of the steps s_1..s_H spent outside the band."""
        return fraction_outside(self.offsets[1:], self.band)


def run_episode(world: CliffWalkWorld, epsilon, seed: int = 0, policy: str = "clone",
                horizon: int = HORIZON) -> Episode:
    """One seeded episode of the clean clone, the recovery clone or the expert.

    The kicks depend only on ``seed`` (and ε), so the three policies of one seed
    face exactly the same mistakes.

    Examples
    --------
    >>> world = make_world(0)
    >>> a = run_episode(world, 0.1, seed=3)
    >>> b = run_episode(world, 0.1, seed=3)
    >>> bool(np.array_equal(a.offsets, b.offsets))
    True
    """
    weights = {"clone": world.w_clone, "recovery": world.w_recovery, "expert": "expert"}
    if policy not in weights:
        raise ValueError(f"policy must be one of {sorted(weights)}; got {policy!r}")
    kicks = kick_schedule(epsilon, horizon, rng=np.random.default_rng(seed))
    y, th = rollout_offsets(weights[policy], kicks)
    return Episode(offsets=y, headings=th, kicks=kicks, band=world.band)


def policy_episode(policy, epsilon, seed: int = 0, band=None, horizon: int = HORIZON) -> Episode:
    """One seeded episode of any policy (a clone's weights, ``"expert"``), under :func:`run_episode`'s kicks.

    ``run_episode(world, ε, seed, policy="clone")`` and
    ``policy_episode(world.w_clone, ε, seed, world.band)`` are the same episode, so a
    DAgger clone can be driven next to the cliff walk's clones under the same kicks.

    Examples
    --------
    >>> world = make_world(0)
    >>> a = policy_episode(world.w_clone, 0.05, seed=2, band=world.band)
    >>> bool(np.allclose(a.offsets, run_episode(world, 0.05, seed=2).offsets))
    True
    """
    band = make_world(0).band if band is None else _check_band(band)
    kicks = kick_schedule(epsilon, horizon, rng=np.random.default_rng(seed))
    y, th = rollout_offsets(policy, kicks)
    return Episode(offsets=y, headings=th, kicks=kicks, band=tuple(band))


@dataclass(frozen=True)
class RecoveryComparison:
    """Mean steps in the band (of H) over seeded episodes, per ε, for each policy.

    ``mean[name]`` and ``sem[name]`` are arrays over ``epsilons`` for
    name in ("clone", "recovery", "expert"); ``left_band[name]`` is the fraction
    of episodes that left the band at least once.
    """

    epsilons: np.ndarray
    horizon: int
    n_episodes: int
    mean: dict
    sem: dict
    left_band: dict

    def table(self) -> str:
        """A plain-text table of the comparison, one row per ε."""
        lines = [f"mean steps in the band (of {self.horizon}) over {self.n_episodes} seeded episodes",
                 f"{'eps':>6} | {'clean demos':>16} | {'with recoveries':>16} | {'expert':>16}"]
        for i, eps in enumerate(self.epsilons):
            cells = [f"{self.mean[k][i]:7.1f} ± {self.sem[k][i]:4.1f}" for k in ("clone", "recovery", "expert")]
            lines.append(f"{eps:6.2f} | " + " | ".join(f"{c:>16}" for c in cells))
        return "\n".join(lines)


def compare_recovery(world: CliffWalkWorld, epsilons=(0.02, 0.05, 0.1, 0.2), n_episodes: int = 300,
                     horizon: int = HORIZON, seed: int = 0) -> RecoveryComparison:
    """Mean steps in band of both clones and the expert, at each ε, under shared seeded kicks.

    Examples
    --------
    >>> cmp = compare_recovery(make_world(0), epsilons=(0.05,), n_episodes=100)
    >>> bool(cmp.mean["recovery"][0] > cmp.mean["clone"][0])
    True
    """
    eps = np.array([check_epsilon(e) for e in np.atleast_1d(epsilons)])
    n_episodes = check_horizon(n_episodes, "n_episodes")
    policies = {"clone": world.w_clone, "recovery": world.w_recovery, "expert": "expert"}
    mean = {k: np.empty(eps.size) for k in policies}
    sem = {k: np.empty(eps.size) for k in policies}
    left = {k: np.empty(eps.size) for k in policies}
    for i, e in enumerate(eps):
        kicks = kick_schedule(e, horizon, n_episodes, rng=np.random.default_rng(seed))
        for name, pol in policies.items():
            y, _ = rollout_offsets(pol, kicks)
            counts = steps_in_band(y, world.band)
            mean[name][i] = counts.mean()
            sem[name][i] = counts.std(ddof=1) / np.sqrt(n_episodes) if n_episodes > 1 else 0.0
            left[name][i] = np.mean(counts < horizon)
    return RecoveryComparison(eps, horizon, n_episodes, mean, sem, left)


# -- DAgger on the same closed loop (chapter 10) -----------------------------------------

#: Episodes DAgger rolls out per round: as many as the demonstrations of :func:`make_world`.
DAGGER_EPISODES = 20
#: Rounds after which chapter 10 measures DAgger (it reports rounds 1..DAGGER_ROUNDS).
DAGGER_ROUNDS = 5
#: Horizons (steps) at which chapter 10 measures every learner's cost; HORIZON is among them.
DAGGER_HORIZONS = (25, 50, 100, 200, 400, 800)


def _visited(offsets, headings) -> np.ndarray:
    """The states at which the policy chose an action: s_0..s_{H−1} while still on the road, as rows."""
    y, th = np.asarray(offsets)[:, :-1], np.asarray(headings)[:, :-1]
    on_road = np.abs(y) <= CLIFF_OFFSET
    return np.column_stack([y[on_road], th[on_road]])


def steered_from(offsets) -> str:
    """One episode's states s_0..s_H, each marked kept or dropped by DAgger's rule, as a text table.

    A DAgger round labels the states the clone *steered from*: s_0..s_{H−1} while the
    car is still on the road. s_H is where the episode ends (no action is taken there),
    and a car past CLIFF_OFFSET is frozen in the ditch and steers no more. The rule is
    the one :func:`dagger_round` applies.

    Parameters
    ----------
    offsets : array_like, shape (H + 1,)
        One episode's offsets, as from :func:`rollout_offsets`.

    Examples
    --------
    >>> print(steered_from([0.0, 1.0, 2.5, 2.5]))
      t | offset (m) | labelled?
      0 |     +0.000 | kept
      1 |     +1.000 | kept
      2 |     +2.500 | dropped: off the road, frozen in the ditch
      3 |     +2.500 | dropped: s_H, the episode ends here
    """
    y = np.asarray(offsets, dtype=float).reshape(-1)
    if y.size < 2:
        raise ValueError(f"offsets must hold s_0..s_H of one episode, at least two states; got {y.size}")
    lines = [f"{'t':>3} | {'offset (m)':>10} | labelled?"]
    for t, v in enumerate(y.tolist()):
        if t == y.size - 1:
            why = "dropped: s_H, the episode ends here"
        elif abs(v) > CLIFF_OFFSET:
            why = "dropped: off the road, frozen in the ditch"
        else:
            why = "kept"
        lines.append(f"{t:>3} | {v:>+10.3f} | {why}")
    return "\n".join(lines)


def dagger_round(w, states, actions, kicks, expert=expert_action) -> tuple:
    """One round of DAgger: roll out the clone, label what it visited, aggregate, refit.

    1. roll out the linear clone ``w`` under ``kicks`` (:func:`rollout_offsets`);
    2. label every state s_t (t = 0..H−1) at which it steered while still on
       the road with ``expert(states)``;
    3. append those pairs to the data set (aggregate, never replace);
    4. refit by least squares: w' = argmin_w ‖Φ w − a‖² on the whole data set
       (:func:`lecture5.cloning.fit_bc`), Ross, Gordon & Bagnell (2011), Algorithm 3.1.

    Parameters
    ----------
    w : array_like, shape (3,)
        The current clone's weights on φ(s) = (offset, heading, 1).
    states : array_like, shape (N, 2)
    actions : array_like, shape (N,)
        The data set so far (N may be 0).
    kicks : array_like, shape (n, H)
        The steering kicks of this round's n episodes, as from :func:`kick_schedule`.
    expert : callable
        Maps states (M, 2) to the expert's actions (M,); :func:`expert_action` by default.

    Returns
    -------
    w_new : ndarray, shape (3,)
    states_new : ndarray, shape (N + M, 2)
        The old states first, then the M visited ones, episode by episode.
    actions_new : ndarray, shape (N + M,)

    Examples
    --------
    >>> world = make_world(0)
    >>> kicks = kick_schedule(0.05, 200, 20, rng=np.random.default_rng(1))
    >>> w, S, A = dagger_round(world.w_clone, world.demos.states, world.demos.actions, kicks)
    >>> len(S) > len(world.demos), bool(np.array_equal(S[:len(world.demos)], world.demos.states))
    (True, True)
    """
    S0 = lane_states(states) if len(states) else np.zeros((0, 2))
    A0 = np.asarray(actions, dtype=float).reshape(-1)
    if A0.shape[0] != S0.shape[0]:
        raise ValueError(f"need one action per state: {S0.shape[0]} states but {A0.shape[0]} actions")
    k = np.asarray(kicks, dtype=float)
    if k.ndim != 2:
        raise ValueError(f"kicks must have shape (n_episodes, H), one row per episode; got shape {k.shape}")
    offsets, headings = rollout_offsets(w, k)
    visited = _visited(offsets, headings)
    labels = np.asarray(expert(visited), dtype=float).reshape(-1)
    S = np.concatenate([S0, visited])
    A = np.concatenate([A0, labels])
    if S.shape[0] == 0:
        raise ValueError("the data set is empty: give at least one (state, action) pair or one visited state")
    return cloning.fit_bc(cloning.lane_features(S), A), S, A


@dataclass(frozen=True)
class DaggerRun:
    """What :func:`dagger` did, round by round (round 0 is behaviour cloning on the demonstrations).

    Attributes
    ----------
    epsilon : float
        Per-step kick probability of the rollouts.
    horizon, n_episodes : int
        Steps per rollout, rollouts per round.
    weights : tuple of ndarray, shape (3,) each
        ``weights[i]`` is the clone after round i; ``weights[0]`` is BC's own fit.
    n_samples : tuple of int
        Size of the data set after each round; ``n_samples[0]`` is the number of demonstrations.
    states, actions : ndarray
        The final aggregated data set. Aggregation only appends, so the data set
        after round i is its first ``n_samples[i]`` rows.
    fit_rmse : tuple of float
        Root-mean-square residual of each round's least-squares fit on its own data set.
    """

    epsilon: float
    horizon: int
    n_episodes: int
    weights: tuple
    n_samples: tuple
    states: np.ndarray
    actions: np.ndarray
    fit_rmse: tuple

    @property
    def n_rounds(self) -> int:
        return len(self.weights) - 1

    def data(self, round_: int) -> tuple:
        """(states, actions) of the data set after round ``round_``."""
        n = self.n_samples[round_]
        return self.states[:n], self.actions[:n]

    def shoulder_gap(self, offset: float = 1.0) -> tuple:
        """Each round's clone minus the expert, in rad/s, at (offset, heading 0) beyond the lane edge.

        Positive: the clone steers back less hard than the expert (it under-corrects).
        """
        return shoulder_gaps(self.weights, offset)

    def table(self, offset: float = 1.0) -> str:
        """A plain-text table: per round, the data set size, the clone's weights, its fit and its shoulder gap."""
        lines = [f"DAgger at eps = {self.epsilon:g}: {self.n_episodes} rollouts of {self.horizon} steps per round",
                 f"{'round':>5} | {'pairs':>6} | {'w (offset, heading, 1)':>24} | {'RMS fit error':>13} | "
                 f"{f'clone - expert at {offset:g} m':>22}"]
        for i, (w, n, r, g) in enumerate(zip(self.weights, self.n_samples, self.fit_rmse, self.shoulder_gap(offset))):
            ws = " ".join(f"{v:7.3f}" for v in w)
            lines.append(f"{i:>5} | {n:>6} | {ws:>24} | {r:>13.3f} | {g:>+22.2f}")
        return "\n".join(lines)


def shoulder_gaps(weights, offset: float = 1.0) -> tuple:
    """For each clone, φ(s)·w − a*(s) at s = (offset, 0): how much weaker than the expert it steers there.

    Examples
    --------
    >>> shoulder_gaps([EXPERT_GAINS], 1.0)
    (1.5,)
    """
    s = np.array([[float(offset), 0.0]])
    a_star = float(expert_action(s)[0])
    return tuple(round(float((cloning.lane_features(s) @ np.asarray(w, float))[0]) - a_star, 12) for w in weights)


def _rmse(w, S, A) -> float:
    return float(np.sqrt(np.mean((cloning.lane_features(S) @ w - A) ** 2)))


def dagger(epsilon, n_rounds: int, n_episodes: int = DAGGER_EPISODES, rng=None, *,
           horizon: int = HORIZON, demos: Demos | None = None) -> DaggerRun:
    """DAgger (Ross, Gordon & Bagnell 2011) on the cliff walk's closed loop.

    Start from behaviour cloning on the clean demonstrations (round 0). Each
    round i = 1..n_rounds then runs :func:`dagger_round`: ``n_episodes``
    rollouts of the current clone from s_0 = (0, 0) under fresh kicks of
    probability ε per step (the kicks of Simulation 5, :func:`kick_schedule`),
    the expert's label on every state the clone steered from, aggregation,
    and a least-squares refit:

        D_i = D_{i−1} ∪ {(s, a*(s)) : s visited by π_{i−1}},   π_i = argmin_w Σ_{D_i} (φ(s)·w − a*(s))².

    The clone stays linear in φ(s) = (offset, heading, 1), so DAgger can move
    its training data to the states it visits, but not give it the expert's
    kink at the lane edge.

    Parameters
    ----------
    epsilon : float in [0, 1]
        Per-step probability of a steering kick during the rollouts.
    n_rounds : int >= 0
    n_episodes : int >= 1
        Rollouts per round, all rolled out at once (vectorized over episodes).
    rng : numpy.random.Generator, optional
        Source of every kick; a fresh unseeded generator if omitted.
    horizon : int >= 1
        Steps per rollout (the cliff walk's HORIZON).
    demos : Demos, optional
        The starting data set; by default the clean in-lane demonstrations of
        ``make_world(0)``, so ``weights[0]`` is the cliff walk's clone.

    Returns
    -------
    DaggerRun

    Raises
    ------
    ValueError
        If ε is outside [0, 1], ``n_rounds`` is negative, ``n_episodes`` or
        ``horizon`` is not a positive integer, or ``demos`` holds no pairs.

    Examples
    --------
    >>> run = dagger(0.05, 2, rng=np.random.default_rng(0))
    >>> len(run.weights), run.n_samples[0], bool(np.allclose(run.weights[0], make_world(0).w_clone))
    (3, 1200, True)
    >>> all(a < b for a, b in zip(run.n_samples, run.n_samples[1:]))
    True
    """
    epsilon = check_epsilon(epsilon)
    n_rounds = check_count(n_rounds, "n_rounds")
    n_episodes = check_horizon(n_episodes, "n_episodes")
    horizon = check_horizon(horizon)
    demos = make_world(0).demos if demos is None else demos
    if len(demos) == 0:
        raise ValueError("demos must hold at least one (state, action) pair to fit round 0; got an empty data set")
    rng = np.random.default_rng() if rng is None else rng
    S, A = lane_states(demos.states), np.asarray(demos.actions, dtype=float)
    w = cloning.fit_bc(cloning.lane_features(S), A)
    weights, sizes, rmse = [w], [len(A)], [_rmse(w, S, A)]
    for _ in range(n_rounds):
        kicks = kick_schedule(epsilon, horizon, n_episodes, rng=rng)
        w, S, A = dagger_round(w, S, A, kicks)
        weights.append(w)
        sizes.append(len(A))
        rmse.append(_rmse(w, S, A))
    return DaggerRun(epsilon=epsilon, horizon=horizon, n_episodes=n_episodes, weights=tuple(weights),
                     n_samples=tuple(sizes), states=S, actions=A, fit_rmse=tuple(rmse))


# -- chapter 10's measurement: every learner's cost against the horizon ------------------

def _steer_many(policies, n):
    """One steering function for len(policies) policies of n episodes each, stacked as rows.

    Linear clones and the expert are evaluated on all rows at once (with their
    own arithmetic); any other callable on its own block of rows.
    """
    kinds = [_policy_fn(p) for p in policies]
    if any(not is_expert and w is None for _, w, is_expert in kinds):
        fns = [_steering_fn(p) for p in policies]
        blocks = [slice(i * n, (i + 1) * n) for i in range(len(policies))]

        def steer(y, th):
            out = np.empty_like(y)
            for fn, rows in zip(fns, blocks):
                out[rows] = fn(y[rows], th[rows])
            return out
        return steer
    # the expert is a* = (−K_OFFSET, −K_HEADING, 0)·φ(s) − d(y): a linear row minus the road's yaw
    # (the same floating-point operations as _expert, so the same values bit for bit)
    lane_rule_w = np.array([-K_OFFSET, -K_HEADING, 0.0])
    W = np.repeat(np.array([lane_rule_w if is_expert else w for _, w, is_expert in kinds]), n, axis=0)
    w0, w1, w2 = W[:, 0].copy(), W[:, 1].copy(), W[:, 2].copy()
    experts = np.repeat([float(is_expert) for _, _, is_expert in kinds], n)
    if not experts.any():
        return lambda y, th: w0 * y + w1 * th + w2
    return lambda y, th: w0 * y + w1 * th + w2 - experts * _road_yaw(y)


def rollout_many(policies, kicks, start=(0.0, 0.0)) -> tuple:
    """:func:`rollout_offsets` of several policies under the same kicks, stepped as one batch.

    Parameters
    ----------
    policies : sequence of weight vectors (3,), ``"expert"`` or callables
    kicks : array_like, shape (n, H)

    Returns
    -------
    offsets, headings : ndarray, shape (len(policies), n, H + 1)

    Examples
    --------
    >>> k = kick_schedule(0.1, 50, 4, rng=np.random.default_rng(0))
    >>> y, _ = rollout_many(["expert", EXPERT_GAINS], k)
    >>> y.shape, bool(np.allclose(y[0], rollout_offsets("expert", k)[0]))
    ((2, 4, 51), True)
    """
    policies = list(policies)
    if not policies:
        raise ValueError("policies must name at least one policy; got none")
    k = np.asarray(kicks, dtype=float)
    if k.ndim != 2:
        raise ValueError(f"kicks must have shape (n_episodes, H); got shape {k.shape}")
    n, horizon = k.shape
    rows = len(policies) * n
    ys, ths = np.empty((rows, horizon + 1)), np.empty((rows, horizon + 1))
    ys[:, 0], ths[:, 0] = (float(v) for v in np.asarray(start, dtype=float).reshape(2))
    _rollout_batch(_steer_many(policies, n), np.tile(k, (len(policies), 1)), ys, ths)
    shape = (len(policies), n, horizon + 1)
    return ys.reshape(shape), ths.reshape(shape)


#: How :class:`LearnerCosts` tables and figures name each learner.
LEARNER_LABELS = {"clone": "BC, clean demos", "recovery": "BC, demos with recoveries", "expert": "expert"}


def learner_label(name: str) -> str:
    """``"dagger 3"`` → ``"DAgger, 3 rounds"``; the others from :data:`LEARNER_LABELS`."""
    if name.startswith("dagger "):
        k = int(name.split()[1])
        return f"DAgger, {k} round{'s' if k != 1 else ''}"
    return LEARNER_LABELS.get(name, name)


@dataclass(frozen=True)
class LearnerCosts:
    """Each learner's cost at each horizon H: mean ± standard error over the same seeded episodes.

    Two costs, both over the steps t = 1..H of an H-step episode:

    * ``"off_road"``: whether the episode left the road (|offset| > CLIFF_OFFSET),
      so its mean is the chance of leaving the road;
    * ``"outside"``: the number of steps spent outside the demonstrated band
      (chapter 8's cost: steps spent off the expert's states).

    ``per_episode[cost][name]`` holds one row per episode and one column per
    horizon; :meth:`mean` and :meth:`sem` (std/√n) summarise it. ``names`` lists the
    learners in display order; ``run`` is the :class:`DaggerRun` of the DAgger
    learners (or None).
    """

    epsilon: float
    horizons: np.ndarray
    n_episodes: int
    band: tuple
    names: tuple
    per_episode: dict
    run: DaggerRun | None = None

    def mean(self, name: str, cost: str = "outside") -> np.ndarray:
        """Mean cost of learner ``name`` at each horizon."""
        return self.per_episode[cost][name].mean(axis=0)

    def sem(self, name: str, cost: str = "outside") -> np.ndarray:
        """Standard error of that mean at each horizon (0 for a single episode)."""
        return _sem(self.per_episode[cost][name])

    def index(self, horizon: int) -> int:
        """Position of ``horizon`` in ``horizons`` (ValueError if it was not measured)."""
        hits = np.flatnonzero(self.horizons == int(horizon))
        if not hits.size:
            raise ValueError(f"horizon {horizon} was not measured; measured: {self.horizons.tolist()}")
        return int(hits[0])

    def gain(self, better: str, worse: str = "clone", horizon: int = HORIZON, cost: str = "outside") -> tuple:
        """(how much lower ``better``'s cost is than ``worse``'s, its standard error) at one horizon.

        Both learners drive the same episodes under the same kicks, so the
        standard error is that of the per-episode differences (paired).
        """
        i = self.index(horizon)
        diff = self.per_episode[cost][worse][:, i] - self.per_episode[cost][better][:, i]
        return float(diff.mean()), float(_sem(diff))

    def growth(self, name: str, h_from: int, h_to: int, cost: str = "outside") -> float:
        """Log–log slope of a learner's cost between two horizons: 1 is linear in H, 2 quadratic.

        ``log(C(h_to) / C(h_from)) / log(h_to / h_from)``; NaN where a cost is 0.
        """
        m = self.mean(name, cost)
        a, b = m[self.index(h_from)], m[self.index(h_to)]
        if a <= 0 or b <= 0:
            return float("nan")
        return float(np.log(b / a) / np.log(h_to / h_from))

    def only(self, names) -> "LearnerCosts":
        """The same measurement restricted to some learners (in the order given)."""
        names = tuple(names)
        missing = [n for n in names if n not in self.names]
        if missing:
            raise ValueError(f"no learner named {missing} in this measurement; it has {list(self.names)}")
        per_episode = {cost: {n: v[n] for n in names} for cost, v in self.per_episode.items()}
        return LearnerCosts(epsilon=self.epsilon, horizons=self.horizons, n_episodes=self.n_episodes,
                            band=self.band, names=names, per_episode=per_episode, run=self.run)

    def combined(self, other: "LearnerCosts") -> "LearnerCosts":
        """These learners and ``other``'s in one table; both must come from the same episodes.

        Raises ``ValueError`` unless ε, the horizons, the number of episodes and the
        band agree (a measurement made with the same ``seed`` then saw the same kicks).
        """
        same = (self.epsilon == other.epsilon and np.array_equal(self.horizons, other.horizons)
                and self.n_episodes == other.n_episodes and tuple(self.band) == tuple(other.band))
        if not same:
            raise ValueError("can only combine measurements of the same epsilon, horizons, episodes and band")
        names = self.names + tuple(n for n in other.names if n not in self.names)
        per_episode = {cost: {**self.per_episode[cost], **other.per_episode[cost]} for cost in self.per_episode}
        return LearnerCosts(epsilon=self.epsilon, horizons=self.horizons, n_episodes=self.n_episodes,
                            band=self.band, names=names, per_episode=per_episode, run=self.run or other.run)

    def table(self, horizon: int = HORIZON) -> str:
        """A plain-text table of both costs at one horizon, one row per learner."""
        i = self.index(horizon)
        lines = [f"eps = {self.epsilon:g}, H = {int(horizon)} steps, {self.n_episodes} episodes "
                 "(the same kicks for every learner); mean ± standard error",
                 f"{'learner':<26} | {'P(leave the road)':>18} | {'steps outside the band':>22}"]
        for name in self.names:
            p = f"{self.mean(name, 'off_road')[i]:.3f} ± {self.sem(name, 'off_road')[i]:.3f}"
            o = f"{self.mean(name)[i]:.1f} ± {self.sem(name)[i]:.1f}"
            lines.append(f"{learner_label(name):<26} | {p:>18} | {o:>22}")
        return "\n".join(lines)


def _sem(x) -> np.ndarray:
    """std/√n along the first axis (0 for a single row)."""
    x = np.asarray(x, dtype=float)
    if x.shape[0] < 2:
        return np.zeros(x.shape[1:])
    return x.std(axis=0, ddof=1) / np.sqrt(x.shape[0])


def learner_costs(policies: dict, epsilon, horizons=DAGGER_HORIZONS, band=None, n_episodes: int = 1000,
                  seed: int = 0, run: DaggerRun | None = None) -> LearnerCosts:
    """Measure every policy's cost at each horizon under the same seeded kicks.

    All policies drive the same ``n_episodes`` episodes of max(horizons) steps
    (kicks from ``kick_schedule(ε, max(horizons), n_episodes, default_rng(seed))``);
    the cost at a shorter horizon H is read off the first H steps of each episode.

    Parameters
    ----------
    policies : dict
        Name → weight vector (3,) or ``"expert"`` (see :func:`rollout_offsets`).
    band : (low, high), optional
        The demonstrated band; ``make_world(0).band`` by default.

    Examples
    --------
    >>> world = make_world(0)
    >>> c = learner_costs({"clone": world.w_clone, "expert": "expert"}, 0.05, (50, 200), n_episodes=200)
    >>> c.mean("expert", "off_road").tolist(), bool(c.mean("clone", "off_road")[1] > c.mean("clone", "off_road")[0])
    ([0.0, 0.0], True)
    """
    epsilon = check_epsilon(epsilon)
    H = np.array(sorted({check_horizon(h) for h in np.atleast_1d(horizons).tolist()}), dtype=int)
    n_episodes = check_horizon(n_episodes, "n_episodes")
    if not policies:
        raise ValueError("policies must map at least one name to a policy; got none")
    band = make_world(0).band if band is None else _check_band(band)
    names = tuple(policies)
    kicks = kick_schedule(epsilon, int(H.max()), n_episodes, rng=np.random.default_rng(seed))
    ys, _ = rollout_many([policies[k] for k in names], kicks)
    y = ys[:, :, 1:]                                            # s_1..s_Hmax
    fell = np.logical_or.accumulate(np.abs(y) > CLIFF_OFFSET, axis=2)[:, :, H - 1].astype(float)
    outside = np.cumsum((y < band[0]) | (y > band[1]), axis=2, dtype=np.int32)[:, :, H - 1].astype(float)
    per_episode = {"off_road": dict(zip(names, fell)), "outside": dict(zip(names, outside))}
    return LearnerCosts(epsilon=epsilon, horizons=H, n_episodes=n_episodes, band=tuple(band), names=names,
                        per_episode=per_episode, run=run)


def compare_learners(epsilon=0.05, n_rounds: int = DAGGER_ROUNDS, horizons=DAGGER_HORIZONS,
                     n_episodes: int = 1000, seed: int = 0, train_seed: int = 100,
                     world: CliffWalkWorld | None = None) -> LearnerCosts:
    """Chapter 10's measurement: BC (clean), BC (with recoveries), DAgger after 1..k rounds, the expert.

    DAgger is trained by :func:`dagger` at this ε on rollouts of the cliff walk's
    HORIZON, with kicks from ``default_rng(train_seed)``; every learner is then
    measured by :func:`learner_costs` on other kicks (from ``seed``), the same
    for all of them.

    Examples
    --------
    >>> c = compare_learners(0.05, n_rounds=1, horizons=(200,), n_episodes=300)
    >>> c.names
    ('clone', 'recovery', 'dagger 1', 'expert')
    >>> bool(c.mean("dagger 1", "off_road")[0] < c.mean("clone", "off_road")[0])
    True
    """
    world = make_world(0) if world is None else world
    run = dagger(epsilon, n_rounds, rng=np.random.default_rng(train_seed), demos=world.demos)
    policies = {"clone": world.w_clone, "recovery": world.w_recovery,
                **{f"dagger {i}": run.weights[i] for i in range(1, run.n_rounds + 1)}, "expert": "expert"}
    return learner_costs(policies, epsilon, horizons, world.band, n_episodes, seed, run=run)


# -- what ε means where: the kick rate, and the clone's own mistake rate on d_π* ----------

#: A clone's action counts as a mistake where it differs from the expert's by more than this (rad/s):
#: ten times the expert's own hand wobble in the demonstrations, a fifteenth of a kick.
MISTAKE_TOL = 0.1


def mistake_rate(policy, epsilon, tol: float = MISTAKE_TOL, n_episodes: int = 1000,
                 horizon: int = HORIZON, seed: int = 0, expert="expert") -> float:
    """Chapter 8's ε for a lane clone: how often it disagrees with the expert on the expert's own states.

    The expert drives ``n_episodes`` episodes under the kicks of Simulation 5
    (probability ``epsilon`` per step, ``kick_schedule(epsilon, horizon, n_episodes,
    default_rng(seed))``); every state s_0..s_{H−1} it steers from is a draw from
    its state distribution d_π*. The result is the fraction of those states where
    |π(s) − a*(s)| > ``tol``: the per-step error rate on the expert's distribution
    that Ross & Bagnell (2010) call ε, with "differs by more than ``tol``" standing in
    for "takes another action" (the actions here are continuous).

    ``epsilon`` is the kick rate, something the world does to every driver; the
    result is a property of the clone. They are two different numbers.

    Parameters
    ----------
    policy : weights (3,) of a linear clone, or a callable on states (N, 2)
    epsilon : float in [0, 1]
        Kick probability per step while the expert drives.
    tol : float > 0
        Disagreement, in rad/s, that counts as a mistake.
    expert : ``"expert"`` or weights (3,)
        The driver whose states and labels define d_π* (``"expert"``: :func:`expert_action`).

    Examples
    --------
    >>> mistake_rate(EXPERT_GAINS, 0.0, n_episodes=5)      # no kicks: the expert never leaves the lane
    0.0
    >>> mistake_rate("expert", 0.1, n_episodes=5)
    0.0
    """
    epsilon = check_epsilon(epsilon)
    if not tol > 0:
        raise ValueError(f"tol must be a positive disagreement in rad/s; got {tol!r}")
    n_episodes = check_horizon(n_episodes, "n_episodes")
    kicks = kick_schedule(epsilon, horizon, n_episodes, rng=np.random.default_rng(seed))
    y, th = rollout_offsets(expert, kicks)
    states = _visited(y, th)
    pi, _, _ = _policy_fn(policy)
    label, _, _ = _policy_fn(expert)
    return float(np.mean(np.abs(np.asarray(pi(states)) - np.asarray(label(states))) > tol))


@dataclass(frozen=True)
class ExpertSwap:
    """The clean clone's failure, with the lane expert and with a linear expert in its place.

    For each ``kind`` in ("kinked", "linear"): ``off_road[kind][who]`` and
    ``outside[kind][who]`` are the mean chance of leaving the road and the mean
    steps outside that world's demonstrated band, for ``who`` in ("expert",
    "clone"), over the same kicks. ``weights[kind]`` is the clone fit on that
    expert's clean in-lane demonstrations.
    """

    epsilon: float
    horizon: int
    n_episodes: int
    weights: dict
    off_road: dict
    outside: dict

    def extra(self, kind: str, cost: str = "outside") -> float:
        """How much worse the clone does than its own expert, in one world."""
        table = self.outside if cost == "outside" else self.off_road
        return float(table[kind]["clone"] - table[kind]["expert"])

    def remaining(self, cost: str = "outside") -> float:
        """The clone's extra cost with the linear expert, as a fraction of its extra cost with the lane expert."""
        return self.extra("linear", cost) / self.extra("kinked", cost)

    def table(self) -> str:
        """A plain-text table: one row per expert and driver."""
        lines = [f"eps = {self.epsilon:g}, H = {self.horizon} steps, {self.n_episodes} episodes (the same kicks "
                 "for every driver)",
                 f"{'expert the clone copies':<28} | {'driver':<6} | {'P(leave the road)':>17} | "
                 f"{'steps outside the band':>22}"]
        names = {"kinked": "lane expert (kink at edge)", "linear": "linear expert"}
        for kind in ("kinked", "linear"):
            for who in ("expert", "clone"):
                lines.append(f"{names[kind]:<28} | {who:<6} | {self.off_road[kind][who]:>17.3f} | "
                             f"{self.outside[kind][who]:>22.1f}")
        return "\n".join(lines)


def swap_in_linear_expert(epsilon=0.05, n_episodes: int = 1000, horizon: int = HORIZON, seed: int = 0,
                          demo_seed: int = 0, gains=LINEAR_EXPERT_GAINS) -> ExpertSwap:
    """Rerun chapter 7's experiment with a linear expert: how much of the clone's failure remains?

    Two worlds, built the same way (:func:`make_world`'s recipe): clean demonstrations
    of an expert, kept inside the lane, and a least-squares clone on them. In the first
    the expert is the lane expert, whose steering has a kink at the lane edge; in the
    second it is the linear expert φ(s)·``gains``, which a linear clone can copy
    exactly. Both clones are then tested with their experts under the same kicks. The
    clone's *extra* cost over its own expert is what distribution shift plus the
    missing kink cost; whatever of it is left with the linear expert is what
    distribution shift alone costs. With the same ``seed`` the kicks are those of
    :func:`compare_learners`, so the lane expert's two rows repeat its numbers.

    Examples
    --------
    >>> swap = swap_in_linear_expert(0.05, n_episodes=200)
    >>> bool(swap.extra("linear") < swap.extra("kinked"))
    True
    """
    epsilon = check_epsilon(epsilon)
    gains = np.asarray(gains, dtype=float).reshape(3)
    kinked = make_world(demo_seed)
    demos = expert_demos(rng=np.random.default_rng(demo_seed),
                         expert=lambda S: cloning.lane_features(S) @ gains).within(LANE_HALF_WIDTH)
    w_linear = cloning.fit_bc(demos.features, demos.actions)
    worlds = {"kinked": ({"expert": "expert", "clone": kinked.w_clone}, kinked.band),
              "linear": ({"expert": gains, "clone": w_linear}, demonstrated_band(demos))}
    # the horizons of compare_learners, so that with the same seed the lane expert's rows are its numbers
    horizons = sorted(set(DAGGER_HORIZONS) | {check_horizon(horizon)})
    off_road, outside = {}, {}
    for kind, (policies, band) in worlds.items():
        c = learner_costs(policies, epsilon, horizons, band, n_episodes, seed)
        i = c.index(horizon)
        off_road[kind] = {who: float(c.mean(who, "off_road")[i]) for who in policies}
        outside[kind] = {who: float(c.mean(who)[i]) for who in policies}
    return ExpertSwap(epsilon=epsilon, horizon=int(horizon), n_episodes=n_episodes,
                      weights={"kinked": kinked.w_clone, "linear": w_linear}, off_road=off_road, outside=outside)

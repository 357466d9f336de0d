"""The closed loop of chapter 7 (Simulation 5, the cliff walk): kicks, episodes, recovery data.

The cliff walk is a cloned policy driving itself off the states it was trained on.
Nothing here is scripted. The cloned policy is fit by :func:`lecture5.cloning.fit_bc`
on expert demonstrations restricted to the lane (the band of demonstrated
states), then run in closed loop in the lane-keeping world of :mod:`lecture5.lane`:

    s_{t+1} = lane_step(s_t, π(s_t) + k_t),

where k_t is a steering kick of ±KICK_SIZE rad/s that happens with probability ε
at each step (the clone's per-step mistake). In the lane the clone is as good as
the expert. A few kicks in the same direction push it out of the band; there the
shoulder pushes outwards, the expert would cancel that push, but the clone never
saw it in its data and under-corrects, so it drifts until it leaves the road
(|offset| > CLIFF_OFFSET), where its state stays frozen. This is the closed loop
breaking the i.i.d. assumption: the policy's own actions choose the states it is
tested on (Ross & Bagnell 2010).

Demonstrations that include mistakes and their corrections
(:func:`lecture5.lane.expert_demos` with ``kick_prob > 0``) show the clone what to
do off the band, and the same linear clone then stays in the band longer at the
same ε and the same kicks (:func:`compare_recovery`).

Why these live here and not in the world:

* :func:`kick_schedule` is the model of the clone's per-step error ε, the knob of
  chapters 7, 8 and 9, not a property of the road;
* :func:`rollout_offsets` (and :func:`rollout_many`, several policies under the same
  kicks) is the closed loop itself, the one batched rollout of the course: every
  episode, comparison, DAgger round and cost measurement steps through it, with any
  :class:`~lecture5.lane.LanePolicy`;
* :func:`make_world` builds the cliff walk's cast, its two clones and their data;
  DAgger (:mod:`lecture5.dagger`) starts from its clean demonstrations.

All random draws go through an explicit ``numpy.random.Generator``; the kicks of
one seed are shared by every ε (common random numbers), so raising ε only adds
kicks. This module builds on :mod:`lecture5.lane` and :mod:`lecture5.cloning`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import cloning
from ._validate import check_epsilon, check_horizon
from .lane import (CLIFF_OFFSET, DT, HORIZON, LANE_HALF_WIDTH, SPEED, Demos, LanePolicy, check_band,
                   demonstrated_band, expert_demos, lane_advance, road_yaw)

__all__ = ["KICK_SIZE", "CliffWalkWorld", "make_world", "kick_schedule", "rollout_offsets", "rollout_many",
           "fraction_outside", "steps_in_band", "Episode", "run_episodes", "run_episode", "RecoveryComparison",
           "compare_recovery"]

#: Size of one steering mistake, in rad/s (applied for one step of DT).
KICK_SIZE = 1.5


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

    @property
    def policies(self) -> dict:
        """The cliff walk's three drivers as :class:`~lecture5.lane.LanePolicy`: clone, recovery, expert."""
        return {"clone": LanePolicy.linear(self.w_clone, "clone"),
                "recovery": LanePolicy.linear(self.w_recovery, "recovery"), "expert": LanePolicy.expert()}

    def policy(self, name: str) -> LanePolicy:
        """One driver by name: ``"clone"``, ``"recovery"`` or ``"expert"``."""
        policies = self.policies
        if name not in policies:
            raise ValueError(f"policy must be one of {sorted(policies)}; got {name!r}")
        return policies[name]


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


# -- the one closed loop -------------------------------------------------------------------

def _check_policy(policy) -> LanePolicy:
    if not isinstance(policy, LanePolicy):
        raise TypeError(f"a policy of the lane must be a LanePolicy (LanePolicy.linear(w) for a clone's weights, "
                        f"LanePolicy.expert(), LanePolicy.from_rule(f)); got {type(policy).__name__}")
    return policy


def _stacked_steering(policies, n: int):
    """One steering function for len(policies) policies of n episodes each, stacked policy by policy.

    Affine policies are evaluated on all rows at once, each row with its own weights and
    the same floating-point operations as :meth:`LanePolicy.steer` (so the same values bit
    for bit); a rule policy on its own block of rows.
    """
    if len(policies) == 1:
        return policies[0].steer
    if any(p.rule is not None for p in policies):
        blocks = [(p, slice(i * n, (i + 1) * n)) for i, p in enumerate(policies)]

        def steer(y, th):
            out = np.empty_like(y)
            for p, rows in blocks:
                out[rows] = p.steer(y[rows], th[rows])
            return out
        return steer
    w0, w1, w2 = (np.repeat(np.array([p.weights[j] for p in policies]), n) for j in range(3))
    road = np.repeat([float(p.cancels_road) for p in policies], n)
    if not road.any():
        return lambda y, th: w0 * y + w1 * th + w2
    return lambda y, th: w0 * y + w1 * th + w2 - road * road_yaw(y)


def _closed_loop(policies, kicks, start):
    """Every policy under the same kicks (n, H): offsets and headings of shape (P, n, H + 1).

    All P·n episodes step together; a car off the road (|offset| > CLIFF_OFFSET) stays
    where it left it.
    """
    n, horizon = kicks.shape
    rows = len(policies) * n
    steer = _stacked_steering(policies, n)
    by_step = np.ascontiguousarray(np.tile(kicks, (len(policies), 1)).T)   # each step reads one row
    y0, th0 = (float(v) for v in np.asarray(start, dtype=float).reshape(2))
    Y, TH = np.empty((horizon + 1, rows)), np.empty((horizon + 1, rows))
    Y[0], TH[0] = y0, th0
    y, th = Y[0].copy(), TH[0].copy()
    on_road = np.abs(y) <= CLIFF_OFFSET
    for t in range(horizon):
        y_next, th_next = lane_advance(y, th, steer(y, th) + by_step[t])
        np.copyto(y, y_next, where=on_road)
        np.copyto(th, th_next, where=on_road)
        on_road &= np.abs(y) <= CLIFF_OFFSET
        Y[t + 1], TH[t + 1] = y, th
    shape = (len(policies), n, horizon + 1)
    return Y.T.reshape(shape), TH.T.reshape(shape)


def rollout_many(policies, kicks, start=(0.0, 0.0)) -> tuple:
    """Several policies in closed loop under the same kicks, stepped as one batch.

    s_{t+1} = lane_step(s_t, π(s_t) + k_t) for every policy π and every episode (row of
    ``kicks``); once |offset| > CLIFF_OFFSET the car has left the road and its state
    stays frozen for the rest of the episode.

    Parameters
    ----------
    policies : sequence of :class:`~lecture5.lane.LanePolicy`
    kicks : array_like, shape (n, H)
    start : (offset, heading)

    Returns
    -------
    offsets, headings : ndarray, shape (len(policies), n, H + 1)

    Examples
    --------
    >>> k = kick_schedule(0.1, 50, 4, rng=np.random.default_rng(0))
    >>> y, _ = rollout_many([LanePolicy.expert(), LanePolicy.linear([-0.4, -2.8, -0.3])], k)
    >>> y.shape, bool(np.array_equal(y[0], rollout_offsets(LanePolicy.expert(), k)[0]))
    ((2, 4, 51), True)
    """
    policies = tuple(_check_policy(p) for p in policies)
    if not policies:
        raise ValueError("policies must name at least one policy; got none")
    k = np.asarray(kicks, dtype=float)
    if k.ndim != 2:
        raise ValueError(f"kicks must have shape (n_episodes, H), one row per episode; got shape {k.shape}")
    return _closed_loop(policies, k, start)


def rollout_offsets(policy, kicks, start=(0.0, 0.0)) -> tuple:
    """Run one ``policy`` in closed loop under ``kicks``; return offsets and headings.

    The same loop as :func:`rollout_many`, for one :class:`~lecture5.lane.LanePolicy`
    and one episode (kicks of shape (H,)) or several (shape (n, H)).

    Returns
    -------
    offsets, headings : ndarray, shape (H + 1,) or (n, H + 1)

    Examples
    --------
    >>> y, th = rollout_offsets(LanePolicy.expert(), np.zeros(5))
    >>> y.shape, bool(np.all(np.abs(y) < 1e-12))
    ((6,), True)
    """
    policy = _check_policy(policy)
    k = np.asarray(kicks, dtype=float)
    if k.ndim not in (1, 2):
        raise ValueError(f"kicks must have shape (H,) or (n, H); got shape {k.shape}")
    ys, ths = _closed_loop((policy,), np.atleast_2d(k), start)
    if k.ndim == 1:
        return ys[0, 0], ths[0, 0]
    return ys[0], ths[0]


# -- what an episode measures ------------------------------------------------------------

def fraction_outside(offsets, band) -> float:
    """Fraction of the given offsets that lie outside the band [low, high] (edges count as inside).

    Examples
    --------
    >>> fraction_outside([0.0, 0.6, -0.5, 0.2], (-0.5, 0.5))
    0.25
    """
    low, high = check_band(band)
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
    low, high = check_band(band)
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


def run_episodes(policies: dict, epsilon, seed: int = 0, band=None, horizon: int = HORIZON) -> dict:
    """One seeded episode of each policy, all under the same kicks, stepped as one batch.

    The kicks are ``kick_schedule(ε, horizon, rng=default_rng(seed))``: they depend only
    on ``seed`` (and ε), so every policy of one seed faces exactly the same mistakes.

    Parameters
    ----------
    policies : dict
        Name → :class:`~lecture5.lane.LanePolicy`.
    band : (low, high), optional
        The demonstrated band; ``make_world(0).band`` by default.

    Returns
    -------
    dict
        Name → :class:`Episode`, in the order of ``policies``.

    Examples
    --------
    >>> world = make_world(0)
    >>> eps = run_episodes(world.policies, 0.05, seed=2, band=world.band)
    >>> sorted(eps), eps["expert"].fell_off is None
    (['clone', 'expert', 'recovery'], True)
    """
    band = make_world(0).band if band is None else check_band(band)
    kicks = kick_schedule(epsilon, horizon, rng=np.random.default_rng(seed))
    ys, ths = rollout_many(list(policies.values()), kicks[None, :])
    return {name: Episode(offsets=y[0], headings=th[0], kicks=kicks, band=tuple(band))
            for name, y, th in zip(policies, ys, ths)}


def run_episode(world: CliffWalkWorld, epsilon, seed: int = 0, policy: str = "clone",
                horizon: int = HORIZON) -> Episode:
    """One seeded episode of the world's clean clone, recovery clone or expert (by name).

    The same episode as ``run_episodes({policy: world.policy(policy)}, ε, seed, world.band)``.

    Examples
    --------
    >>> world = make_world(0)
    >>> a = run_episode(world, 0.1, seed=3)
    >>> b = run_episode(world, 0.1, seed=3)
    >>> bool(np.array_equal(a.offsets, b.offsets))
    True
    """
    return run_episodes({policy: world.policy(policy)}, epsilon, seed, world.band, horizon)[policy]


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
    policies = world.policies
    mean = {k: np.empty(eps.size) for k in policies}
    sem = {k: np.empty(eps.size) for k in policies}
    left = {k: np.empty(eps.size) for k in policies}
    for i, e in enumerate(eps):
        kicks = kick_schedule(e, horizon, n_episodes, rng=np.random.default_rng(seed))
        ys, _ = rollout_many(list(policies.values()), kicks)
        for name, y in zip(policies, ys):
            counts = steps_in_band(y, world.band)
            mean[name][i] = counts.mean()
            sem[name][i] = counts.std(ddof=1) / np.sqrt(n_episodes) if n_episodes > 1 else 0.0
            left[name][i] = np.mean(counts < horizon)
    return RecoveryComparison(eps, horizon, n_episodes, mean, sem, left)

"""Simulation 5, the cliff walk: a cloned policy driving itself off the states it was trained on.

Nothing here is scripted. The cloned policy is fit by :func:`lecture5.bc.fit_bc`
on expert demonstrations restricted to the lane (the band of demonstrated
states), then run in closed loop in the lane-keeping world of :mod:`lecture5.bc`:

    s_{t+1} = lane_step(s_t, π(s_t) + k_t),

where k_t is a steering kick of ±KICK_SIZE rad/s that happens with probability ε
at each step (the clone's per-step mistake). In the lane the clone is as good as
the expert. A few kicks in the same direction push it out of the band; there the
shoulder pushes outwards, the expert would cancel that push, but the clone never
saw it in its data and under-corrects, so it drifts until it leaves the road
(|offset| > CLIFF_OFFSET). This is the closed loop breaking the i.i.d. assumption:
the policy's own actions choose the states it is tested on (Ross & Bagnell 2010).

Demonstrations that include mistakes and their corrections
(:func:`lecture5.bc.expert_demos` with ``kick_prob > 0``) show the clone what
to do off the band, and the same linear clone then stays in the band longer at
the same ε and the same kicks (:func:`compare_recovery`).

All random draws go through an explicit ``numpy.random.Generator``; the kicks of
one seed are shared by every ε (common random numbers), so raising ε only adds
kicks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import check_epsilon, check_horizon
from .bc import (CROSSWIND, DT, K_HEADING, K_OFFSET, LANE_HALF_WIDTH, SHOULDER_PUSH, SPEED, Demos, expert_action,
                 expert_demos, fit_bc, lane_features, road_yaw)

__all__ = ["KICK_SIZE", "CLIFF_OFFSET", "HORIZON", "CliffWalkWorld", "make_world", "demonstrated_band",
           "kick_schedule", "rollout_offsets", "Episode", "run_episode", "fraction_outside",
           "steps_in_band", "RecoveryComparison", "compare_recovery"]

#: Size of one steering mistake, in rad/s (applied for one step of DT).
KICK_SIZE = 1.5
#: Lateral offset beyond which the car has left the road, in m; it then stays there.
CLIFF_OFFSET = 2.0
#: Steps in one episode of the cliff walk (one step is 1 m of road).
HORIZON = 200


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

    The clean clone is fit with :func:`~lecture5.bc.fit_bc` on expert demos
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
                          w_clone=fit_bc(demos.features, demos.actions),
                          w_recovery=fit_bc(recovery.features, recovery.actions),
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
    return (lambda S: lane_features(S) @ w), w, False


def rollout_offsets(policy, kicks, start=(0.0, 0.0)) -> tuple:
    """Run ``policy`` in closed loop under ``kicks``; return offsets and headings.

    s_{t+1} = lane_step(s_t, π(s_t) + k_t); once |offset| > CLIFF_OFFSET the car
    has left the road and its state stays frozen for the rest of the episode.
    The loop inlines :func:`lecture5.bc.lane_step` (the tests check that it
    agrees with it step by step) so that a 200-step episode takes well under a
    millisecond.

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
    pi, w, is_expert = _policy_fn(policy)
    k = np.asarray(kicks, dtype=float)
    single = k.ndim == 1
    k = np.atleast_2d(k)
    if k.ndim != 2:
        raise ValueError(f"kicks must have shape (H,) or (n, H); got shape {np.shape(kicks)}")
    n, horizon = k.shape
    y0, th0 = (float(v) for v in np.asarray(start, dtype=float).reshape(2))
    ys = np.empty((n, horizon + 1))
    ths = np.empty((n, horizon + 1))
    if n == 1 and (w is not None or is_expert):
        ys[0], ths[0] = _rollout_scalar(w, k[0].tolist(), y0, th0)
    else:
        y, th = np.full(n, y0), np.full(n, th0)
        ys[:, 0], ths[:, 0] = y, th
        on_road = np.abs(y) <= CLIFF_OFFSET
        for t in range(horizon):
            a = pi(np.column_stack([y, th])) + k[:, t]
            y_next = y + DT * SPEED * th
            th_next = th + DT * (a + road_yaw(y))
            y, th = np.where(on_road, y_next, y), np.where(on_road, th_next, th)
            on_road &= np.abs(y) <= CLIFF_OFFSET
            ys[:, t + 1], ths[:, t + 1] = y, th
    if single:
        return ys[0], ths[0]
    return ys, ths


def _rollout_scalar(w, kicks, y, th):
    """The same loop on Python floats, for one episode of a linear clone (w) or of the expert (w None)."""
    w0, w1, w2 = (float(v) for v in w) if w is not None else (0.0, 0.0, 0.0)
    ys, ths = [y], [th]
    on_road = abs(y) <= CLIFF_OFFSET
    for kick in kicks:
        if on_road:
            push = SHOULDER_PUSH * max(abs(y) - LANE_HALF_WIDTH, 0.0) * (1.0 if y > 0 else -1.0 if y < 0 else 0.0)
            yaw = CROSSWIND + push
            if w is None:
                a = -K_OFFSET * y - K_HEADING * th - yaw
            else:
                a = w0 * y + w1 * th + w2
            y, th = y + DT * SPEED * th, th + DT * (a + kick + yaw)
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

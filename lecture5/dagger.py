"""DAgger on the cliff walk's closed loop, and chapter 9's measurement of every learner against H.

DAgger (Ross, Gordon & Bagnell 2011) starts from behaviour cloning on the clean
demonstrations and, round after round, rolls out its current clone in the closed
loop of :mod:`lecture5.cliffwalk`, asks the expert to label every state the clone
steered from, aggregates and refits:

    D_i = D_{i−1} ∪ {(s, a*(s)) : s visited by π_{i−1}},   π_i = argmin_w Σ_{D_i} (φ(s)·w − a*(s))².

The clone stays linear in φ(s) = (offset, heading, 1), so DAgger moves its training
data to the states it visits, but cannot give it the expert's kink at the lane edge.

Chapter 9 then measures every learner (BC on clean demos, BC on demos with
recoveries, DAgger after 1..k rounds, the expert) on the same seeded episodes, at
several horizons H: the chance of leaving the road and the steps spent outside the
demonstrated band, chapter 8's cost, whose growth with H (like ε·H or ε·H²) is the
point (:func:`learner_costs`, :func:`compare_learners`).

Every rollout is :func:`lecture5.cliffwalk.rollout_offsets` or
:func:`~lecture5.cliffwalk.rollout_many` with :class:`~lecture5.lane.LanePolicy`
drivers; the kicks are :func:`~lecture5.cliffwalk.kick_schedule`'s. This module
builds on :mod:`lecture5.cliffwalk` (and through it the lane world) and
:mod:`lecture5.cloning`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import cloning
from ._validate import check_count, check_epsilon, check_horizon, lane_states
from .cliffwalk import CliffWalkWorld, kick_schedule, make_world, rollout_many, rollout_offsets
from .lane import CLIFF_OFFSET, HORIZON, Demos, LanePolicy, check_band, expert_action

__all__ = ["DAGGER_EPISODES", "DAGGER_ROUNDS", "DAGGER_HORIZONS", "dagger_round", "DaggerRun", "dagger",
           "shoulder_gaps", "LEARNER_LABELS", "learner_label", "LearnerCosts", "learner_costs", "compare_learners"]

#: Episodes DAgger rolls out per round: as many as the demonstrations of :func:`make_world`.
DAGGER_EPISODES = 20
#: Rounds after which chapter 9 measures DAgger (it reports rounds 1..DAGGER_ROUNDS).
DAGGER_ROUNDS = 5
#: Horizons (steps) at which chapter 9 measures every learner's cost; HORIZON is among them.
DAGGER_HORIZONS = (25, 50, 100, 200, 400, 800)


def _visited(offsets, headings) -> np.ndarray:
    """The states at which the policy chose an action: s_0..s_{H−1} while still on the road, as rows."""
    y, th = np.asarray(offsets)[:, :-1], np.asarray(headings)[:, :-1]
    on_road = np.abs(y) <= CLIFF_OFFSET
    return np.column_stack([y[on_road], th[on_road]])


def dagger_round(w, states, actions, kicks, expert=expert_action) -> tuple:
    """One round of DAgger: roll out the clone, label what it visited, aggregate, refit.

    1. roll out the linear clone ``w`` under ``kicks``
       (:func:`~lecture5.cliffwalk.rollout_offsets` of ``LanePolicy.linear(w)``);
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
        The steering kicks of this round's n episodes, as from :func:`~lecture5.cliffwalk.kick_schedule`.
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
    offsets, headings = rollout_offsets(LanePolicy.linear(w), k)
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
    >>> from lecture5.lane import EXPERT_GAINS
    >>> shoulder_gaps([EXPERT_GAINS], 1.0)
    (1.5,)
    """
    s = np.array([[float(offset), 0.0]])
    a_star = float(expert_action(s)[0])
    return tuple(round(float((cloning.lane_features(s) @ np.asarray(w, float))[0]) - a_star, 12) for w in weights)


def _rmse(w, S, A) -> float:
    return float(np.sqrt(np.mean((cloning.lane_features(S) @ w - A) ** 2)))


def _round_zero(demos: Demos) -> tuple:
    """The starting data set (states, actions) of :func:`dagger`; ``ValueError`` if it is empty."""
    if len(demos) == 0:
        raise ValueError("demos must hold at least one (state, action) pair to fit round 0; got an empty data set")
    return lane_states(demos.states), np.asarray(demos.actions, dtype=float)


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
        The starting data set; by default ``make_world(0).demos``, so ``weights[0]`` is the cliff walk's clone.

    Returns
    -------
    DaggerRun

    Raises
    ------
    ValueError
        For ε outside [0, 1], a negative ``n_rounds``, ``n_episodes`` or ``horizon`` < 1, or empty ``demos``.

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
    S, A = _round_zero(make_world(0).demos if demos is None else demos)
    rng = np.random.default_rng() if rng is None else rng
    w = cloning.fit_bc(cloning.lane_features(S), A)
    weights, sizes, rmse = [w], [len(A)], [_rmse(w, S, A)]
    for _ in range(n_rounds):
        w, S, A = dagger_round(w, S, A, kick_schedule(epsilon, horizon, n_episodes, rng=rng))
        weights.append(w)
        sizes.append(len(A))
        rmse.append(_rmse(w, S, A))
    return DaggerRun(epsilon=epsilon, horizon=horizon, n_episodes=n_episodes, weights=tuple(weights),
                     n_samples=tuple(sizes), states=S, actions=A, fit_rmse=tuple(rmse))


# -- chapter 9's measurement: every learner's cost against the horizon ------------------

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
        Name → :class:`~lecture5.lane.LanePolicy`.
    band : (low, high), optional
        The demonstrated band; ``make_world(0).band`` by default.

    Examples
    --------
    >>> world = make_world(0)
    >>> drivers = {"clone": LanePolicy.linear(world.w_clone), "expert": LanePolicy.expert()}
    >>> c = learner_costs(drivers, 0.05, (50, 200), n_episodes=200)
    >>> c.mean("expert", "off_road").tolist(), bool(c.mean("clone", "off_road")[1] > c.mean("clone", "off_road")[0])
    ([0.0, 0.0], True)
    """
    epsilon = check_epsilon(epsilon)
    H = np.array(sorted({check_horizon(h) for h in np.atleast_1d(horizons).tolist()}), dtype=int)
    n_episodes = check_horizon(n_episodes, "n_episodes")
    if not policies:
        raise ValueError("policies must map at least one name to a policy; got none")
    band = make_world(0).band if band is None else check_band(band)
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
    """Chapter 9's measurement: BC (clean), BC (with recoveries), DAgger after 1..k rounds, the expert.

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
    policies = {"clone": world.policy("clone"), "recovery": world.policy("recovery"),
                **{f"dagger {i}": LanePolicy.linear(run.weights[i], f"dagger {i}") for i in range(1, run.n_rounds + 1)},
                "expert": LanePolicy.expert()}
    return learner_costs(policies, epsilon, horizons, world.band, n_episodes, seed, run=run)

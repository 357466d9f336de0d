"""Distribution shift in the lane world: what ε means there, which states a learner is labelled on,
and how much of the clone's failure is the expert's kink.

Chapter 8's ε is a clone's per-step mistake rate on the expert's own state distribution
d_π* (Ross & Bagnell 2010). In the lane world (chapters 7 and 9) ε is something else: the
probability of an external kick, which hits every driver, the expert included.
:func:`mistake_rate` measures the first for a lane clone, under the second;
:func:`swap_in_linear_expert` reruns chapter 7's recipe with an expert that has no kink at
the lane edge, so that what is left of the clone's failure is distribution shift alone;
:func:`steered_from` shows, on one episode, the states a DAgger round labels: the clone's
own distribution, as :func:`lecture5.dagger.dagger_round` collects it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import cloning
from ._validate import check_epsilon, check_horizon
from .cliffwalk import kick_schedule, make_world, rollout_offsets
from .dagger import DAGGER_HORIZONS, _visited, learner_costs
from .lane import CLIFF_OFFSET, HORIZON, LANE_HALF_WIDTH, LINEAR_EXPERT_GAINS, LanePolicy, demonstrated_band, expert_demos

__all__ = ["steered_from", "MISTAKE_TOL", "mistake_rate", "ExpertSwap", "swap_in_linear_expert"]


def steered_from(offsets) -> str:
    """One episode's states s_0..s_H, each marked kept or dropped by DAgger's rule, as a text table.

    A DAgger round labels the states the clone *steered from*: s_0..s_{H−1} while the
    car is still on the road. s_H is where the episode ends (no action is taken there),
    and a car past CLIFF_OFFSET is frozen in the ditch and steers no more. The rule is
    the one :func:`lecture5.dagger.dagger_round` applies.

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


#: A clone's action counts as a mistake where it differs from the expert's by more than this (rad/s):
#: ten times the expert's own hand wobble in the demonstrations, a fifteenth of a kick.
MISTAKE_TOL = 0.1


def mistake_rate(policy, epsilon, tol: float = MISTAKE_TOL, n_episodes: int = 1000,
                 horizon: int = HORIZON, seed: int = 0, expert: LanePolicy | None = None) -> float:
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
    policy : LanePolicy (or weights (3,) of a linear clone)
    epsilon : float in [0, 1]
        Kick probability per step while the expert drives.
    tol : float > 0
        Disagreement, in rad/s, that counts as a mistake.
    expert : LanePolicy
        The driver whose states and labels define d_π* (by default the lane expert).

    Examples
    --------
    >>> mistake_rate(LanePolicy.linear(make_world(0).w_clone), 0.0, n_episodes=5)   # no kicks: in the lane
    0.0
    >>> mistake_rate(LanePolicy.expert(), 0.1, n_episodes=5)
    0.0
    """
    epsilon = check_epsilon(epsilon)
    if not tol > 0:
        raise ValueError(f"tol must be a positive disagreement in rad/s; got {tol!r}")
    n_episodes = check_horizon(n_episodes, "n_episodes")
    policy = policy if isinstance(policy, LanePolicy) else LanePolicy.linear(policy)
    expert = LanePolicy.expert() if expert is None else expert
    kicks = kick_schedule(epsilon, horizon, n_episodes, rng=np.random.default_rng(seed))
    y, th = rollout_offsets(expert, kicks)
    states = _visited(y, th)
    return float(np.mean(np.abs(np.asarray(policy(states)) - np.asarray(expert(states))) > tol))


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
    worlds = {"kinked": ({"expert": LanePolicy.expert(), "clone": LanePolicy.linear(kinked.w_clone)}, kinked.band),
              "linear": ({"expert": LanePolicy.linear(gains), "clone": LanePolicy.linear(w_linear)},
                         demonstrated_band(demos))}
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

"""Self-checks of chapter 2 (policy and trajectory): a stochastic policy array, a trajectory
sampler, a Monte Carlo estimate, and the quiz. No hint contains an expected value."""

from __future__ import annotations

import numpy as np

from ..mdp import LEFT, RIGHT, STAY, hallway, lean_toward_dock, stay_put, toward_dock
from ..evaluation import reach_probability
from . import (check_personal, Case, Mistake, as_array, as_number, call_student, call_student_many, check_choice, check_function,
               check_value,
               fail, first_hint, passed)

__all__ = ["check_policy_08", "check_sample_trajectory",
           "check_reach_estimate", "check_quiz", "check_my_trajectory"]

_SWAP = [RIGHT, STAY, LEFT]
_SWAPPED = "left and right are swapped: the action order is 0 = left, 1 = stay, 2 = right."


def check_policy_08(policy) -> None:
    """Check the 0.8-right / 0.2-left policy of the 6-tile hallway (stay on the dock)."""
    ref = lean_toward_dock(hallway())
    check_value(
        "Exercise 2.1 (policy_08)", policy, convert=as_array, answers=[(lambda: ref, "")],
        compare=lambda pi, want: pi.shape == want.shape and np.allclose(pi, want),
        mistakes=[
            Mistake("the array is transposed: a policy is indexed policy[s, a], shape (S, A).",
                    test=lambda pi: pi.shape == (3, 6)),
            Mistake(lambda pi: f"a policy of the 6-tile hallway has shape (S, A) = (6, 3); yours has shape "
                               f"{pi.shape}.", test=lambda pi: pi.shape != ref.shape),
            Mistake("each row policy[s, :] is a distribution over actions: non-negative, summing to 1.",
                    test=lambda pi: np.any(pi < 0) or np.abs(pi.sum(axis=1) - 1).max() > 1e-9),
            Mistake(_SWAPPED, test=lambda pi: np.allclose(pi[:5], ref[:5, _SWAP])),
            Mistake("on tiles 0 to 4 the robot steps right with probability 0.8 and left with 0.2, and never "
                    "stays.", test=lambda pi: not np.allclose(pi[:5], ref[:5])),
        ],
        otherwise="on the dock (tile 5) the robot stays with probability 1.")


_LABEL_2 = "Exercise 2.2 (sample_trajectory)"
_ONE_STEP = "a horizon of H steps visits H + 1 states s_0, ..., s_H."


def _states(label, out, what=None):
    try:
        return [int(s) for s in out]
    except (TypeError, ValueError):
        fail(label, "sample_trajectory must return the visited states s_0, s_1, ... as a list of ints.")


def _walk(mdp, policy_name, policy, start, horizon, expected, otherwise, *mistakes):
    """A case whose trajectory is known: ``expected``, else the first mistake it shows, else ``otherwise``."""
    return Case(f"sample_trajectory(mdp, {policy_name}, {start}, {horizon}, rng)",
                (mdp, policy, start, horizon, np.random.default_rng(0)), prefix="",
                judge=lambda got: None if got == expected else first_hint(got, mistakes) or otherwise)


def _walks(mdp):
    left = np.zeros((6, 3))
    left[:, LEFT] = 1.0
    return [
        _walk(mdp, "always_right", toward_dock(mdp), 0, 10, [0, 1, 2, 3, 4, 5],
              "with 'always right' from tile 0 and a long horizon, the robot should walk tile by tile to the "
              "dock and stop there.",
              Mistake("the start state s_0 is missing: the list begins with s_0, then s_1, ...",
                      test=lambda got: got == [1, 2, 3, 4, 5]),
              Mistake("the trajectory must begin with the start state s_0.",
                      test=lambda got: got[:1] not in ([], [0])),
              Mistake("the rollout must stop once it reaches the dock (a terminal state).",
                      test=lambda got: len(got) > 6 and got[:6] == [0, 1, 2, 3, 4, 5]),
              Mistake("with 'always right' the robot moved left: the action order is 0 = left, 1 = stay, "
                      "2 = right.", test=lambda got: got[1:2] == [0])),
        _walk(mdp, "always_stay", stay_put(mdp), 2, 3, [2, 2, 2, 2],
              "with 'always stay' the robot must stay on its tile for every step of the horizon.",
              Mistake("one step too few: " + _ONE_STEP, test=lambda got: len(got) == 3),
              Mistake("one step too many: " + _ONE_STEP, test=lambda got: len(got) == 5)),
        _walk(mdp, "always_left", left, 1, 3, [1, 0, 0, 0],
              "with 'always left' from tile 1 the robot reaches tile 0 and then bumps the wall."),
        _walk(mdp, "always_right", toward_dock(mdp), 5, 4, [5],
              "starting on the dock, the trajectory is just [5]: nothing happens after a terminal state."),
    ]


def _check_sampling(label, sample_trajectory, mdp) -> None:
    """Reproducible from the rng, random across seeds, and 0.8/0.2 in its first steps."""
    p08 = lean_toward_dock(mdp)

    def runs(calls):
        outs = call_student_many(label, sample_trajectory, [(mdp, p08, start, horizon, rng)
                                                            for start, horizon, rng in calls],
                                 what="sample_trajectory")
        return [_states(label, out) for out in outs]

    seed = np.random.default_rng
    pairs = runs([(0, 12, seed(k)) for k in range(10) for _ in range(2)])
    if any(a != b for a, b in zip(pairs[0::2], pairs[1::2])):
        fail(label, "two calls with the same seed gave different trajectories: draw every random number "
                    "from the rng argument, never from np.random directly.")
    if len({tuple(t) for t in runs([(3, 6, seed(s)) for s in range(20)])}) == 1:
        fail(label, "20 different seeds all gave the same trajectory: the actions must be sampled from "
                    "policy[s] with the rng, not always the most likely one.")
    rng = seed(2024)
    share_right = float(np.mean([t[-1] == 4 for t in runs([(3, 1, rng)] * 1500)]))
    if abs(share_right - 0.2) < 0.05:
        fail(label, "the robot steps right about 20% of the time under the 0.8-right policy: are the "
                    "action columns swapped?")
    if abs(share_right - 0.8) > 0.05:
        fail(label, "under the 0.8-right policy the share of first steps to the right is off: sample the "
                    "action from policy[s], then the next state from P[s, a].")


def check_sample_trajectory(sample_trajectory) -> None:
    """Check ``sample_trajectory(mdp, policy, start, horizon, rng)`` → [s_0, ..., s_T]."""
    mdp = hallway()
    check_function(_LABEL_2, sample_trajectory, name="sample_trajectory", cases=_walks(mdp),
                   convert=_states, success=None)
    _check_sampling(_LABEL_2, sample_trajectory, mdp)
    passed(_LABEL_2, "Deterministic cases, reproducibility and the 0.8/0.2 statistics all check out.")


def check_reach_estimate(p_hat, n_robots: int = 2000, horizon: int = 4, start: int = 3) -> None:
    """Check a Monte Carlo estimate of P(at the dock within ``horizon`` steps from ``start``)."""
    mdp = hallway()

    def reach(p_right=0.8, steps=horizon):
        return reach_probability(mdp, lean_toward_dock(mdp, p_right), start, steps)

    def detail(x, exact):
        std_err = (exact * (1 - exact) / n_robots) ** 0.5
        return (f"The exact probability is {exact:.4f}; your estimate is off by {abs(x - exact):.4f}, "
                f"about {abs(x - exact) / std_err:.1f} standard errors of a {n_robots}-robot average.")

    check_value(
        "Exercise 2.3 (p_hat)", p_hat, convert=as_number, answers=[(reach, detail)],
        compare=lambda x, y: abs(x - y) <= 0.03,
        rules=[Mistake("a probability lies between 0 and 1.", test=lambda x: not 0.0 <= x <= 1.0),
               Mistake(f"p_hat should be the fraction of your {n_robots} sampled robots that reached the dock.",
                       test=lambda x: abs(x * n_robots - round(x * n_robots)) > 1e-6)],
        mistakes=[Mistake("that looks like the estimate for one step fewer: did your horizon stop early?",
                          lambda: reach(steps=horizon - 1)),
                  Mistake("that looks like the policy with left and right swapped.", lambda: reach(0.2))],
        otherwise="your estimate is too far from the exact probability for sampling noise: count a robot "
                  "when its trajectory ends on the dock within the horizon.")


def check_quiz(choice) -> None:
    """The chapter question: two robots, one stochastic policy, same start."""
    check_choice(
        choice, label="Chapter 2 question", answer="904a0e23dc94ec57",
        feedback={
            "a": "That holds for a deterministic policy. This one gives probabilities: the same tile gives the "
                 "same odds, not the same move.",
            "b": "The policy steps left with probability 0.2 on every tile, blocked or not: four moves right and "
                 "two left is a perfectly possible run of it.",
            "c": "Right. Each step draws a fresh action from π(· | s), so one policy yields a whole distribution "
                 "of trajectories: 2 moves with probability 0.8², longer runs with smaller chances. Running it "
                 "again samples another trajectory, not another policy.",
            "d": "The hallway's moves are deterministic: a step right always lands one tile to the right. The "
                 "randomness here is in the policy's own draws."})

# ---------------------------------------------------------------------------
# Exercise 2.4: now yours -- the probability of a trajectory under the student's own policy.

def _trajectory_prob(n, factors=None):
    probs = {"R": n.p_right, "S": n.p_stay, "L": n.p_left} if factors is None else factors
    out = 1.0
    for a in n.actions:
        out *= probs[a]
    return out


_TRAJECTORY_MISTAKES = [
    ("You added the probabilities of the steps; the steps are chosen one after the other, independently, "
     "so their probabilities multiply.", lambda n: sum({"R": n.p_right, "S": n.p_stay, "L": n.p_left}[a]
                                                       for a in n.actions)),
    ("You used P(right) for every step; each step's factor is the probability of the action taken there.",
     lambda n: n.p_right ** len(n.actions)),
    ("You left out a factor: the probability has one factor per action of the sequence.",
     lambda n: _trajectory_prob(n) / {"R": n.p_right, "S": n.p_stay, "L": n.p_left}[n.actions[-1]]),
    ("You swapped two of the probabilities: check which action each factor belongs to.",
     lambda n: _trajectory_prob(n, {"R": n.p_right, "S": n.p_left, "L": n.p_stay})),
    ("That is the probability of the other actions at each step (1 − π(a|s)), not of the ones taken.",
     lambda n: _trajectory_prob(n, {"R": 1 - n.p_right, "S": 1 - n.p_stay, "L": 1 - n.p_left})),
]


def check_my_trajectory(p_mine) -> None:
    """Now yours: the probability of the printed action sequence under the printed policy (4 decimals)."""
    check_personal(p_mine, label="Exercise 2.4", item="trajectory", answer=_trajectory_prob, decimals=4,
                   mistakes=_TRAJECTORY_MISTAKES,
                   otherwise="Write one factor π(a_t|s_t) per action of the sequence and multiply them; the "
                             "check compares to 4 decimals.",
                   explanation="The moves of this hallway are certain, so only the policy's coins count.")

"""Self-checks of chapter 2 (policy and trajectory): a stochastic policy array, a trajectory
sampler, a Monte Carlo estimate, and the quiz. No hint contains an expected value."""

from __future__ import annotations

import numpy as np

from ..mdp import LEFT, RIGHT, STAY, hallway, stay_put, toward_dock
from ..trajectories import reach_probability, right_left_policy
from . import check_choice, fail, passed, require, _as_number
from .ch00 import _no_library

__all__ = ["check_policy_08", "check_sample_trajectory",
           "check_reach_estimate", "check_quiz"]


def check_policy_08(policy) -> None:
    """Check the 0.8-right / 0.2-left policy of the 6-tile hallway (stay on the dock)."""
    label = "Exercise 2.1 (policy_08)"
    require(policy, label)
    mdp = hallway()
    ref = right_left_policy(mdp)
    try:
        pi = np.asarray(policy, dtype=float)
    except (TypeError, ValueError):
        fail(label, "policy_08 must be a numeric array of shape (S, A).")
    if pi.shape == (3, 6):
        fail(label, "the array is transposed: a policy is indexed policy[s, a], shape (S, A).")
    if pi.shape != ref.shape:
        fail(label, f"a policy of the 6-tile hallway has shape (S, A) = (6, 3); yours has shape {pi.shape}.")
    if np.any(pi < 0) or np.abs(pi.sum(axis=1) - 1).max() > 1e-9:
        fail(label, "each row policy[s, :] is a distribution over actions: non-negative, summing to 1.")
    if np.allclose(pi[:5], ref[:5, [RIGHT, STAY, LEFT]]):
        fail(label, "left and right are swapped: the action order is 0 = left, 1 = stay, 2 = right.")
    if not np.allclose(pi[:5], ref[:5]):
        fail(label, "on tiles 0 to 4 the robot steps right with probability 0.8 and left with 0.2, "
                    "and never stays.")
    if not np.allclose(pi[5], ref[5]):
        fail(label, "on the dock (tile 5) the robot stays with probability 1.")
    passed(label)


def _states(out, label):
    try:
        return [int(s) for s in out]
    except (TypeError, ValueError):
        fail(label, "sample_trajectory must return the visited states s_0, s_1, ... as a list of ints.")


def check_sample_trajectory(sample_trajectory) -> None:
    """Check ``sample_trajectory(mdp, policy, start, horizon, rng)`` → [s_0, ..., s_T]."""
    label = "Exercise 2.2 (sample_trajectory)"
    require(sample_trajectory, label)
    mdp = hallway()
    left = np.zeros((6, 3))
    left[:, LEFT] = 1.0

    def run(policy, start, horizon, seed=0):
        try:
            return _states(sample_trajectory(mdp, policy, start, horizon, np.random.default_rng(seed)), label)
        except NotImplementedError:
            raise
        except Exception as exc:  # noqa: BLE001
            fail(label, f"sample_trajectory raised {type(exc).__name__}: {exc}.")

    _no_library(label, sample_trajectory, mdp, right_left_policy(mdp), 3, 5, np.random.default_rng(0))
    right = run(toward_dock(mdp), 0, 10)
    if right == [1, 2, 3, 4, 5]:
        fail(label, "the start state s_0 is missing: the list begins with s_0, then s_1, ...")
    if right and right[0] != 0:
        fail(label, "the trajectory must begin with the start state s_0.")
    if len(right) > 6 and right[:6] == [0, 1, 2, 3, 4, 5]:
        fail(label, "the rollout must stop once it reaches the dock (a terminal state).")
    if right != [0, 1, 2, 3, 4, 5]:
        if right and right[1:2] == [0]:
            fail(label, "with 'always right' the robot moved left: the action order is 0 = left, "
                        "1 = stay, 2 = right.")
        fail(label, "with 'always right' from tile 0 and a long horizon, the robot should walk tile by "
                    "tile to the dock and stop there.")
    stay = run(stay_put(mdp), 2, 3)
    if len(stay) == 3:
        fail(label, "one step too few: a horizon of H steps visits H + 1 states s_0, ..., s_H.")
    if len(stay) == 5:
        fail(label, "one step too many: a horizon of H steps visits H + 1 states s_0, ..., s_H.")
    if stay != [2, 2, 2, 2]:
        fail(label, "with 'always stay' the robot must stay on its tile for every step of the horizon.")
    if run(left, 1, 3) != [1, 0, 0, 0]:
        fail(label, "with 'always left' from tile 1 the robot reaches tile 0 and then bumps the wall.")
    if run(toward_dock(mdp), 5, 4) != [5]:
        fail(label, "starting on the dock, the trajectory is just [5]: nothing happens after a terminal state.")
    p08 = right_left_policy(mdp)
    if any(run(p08, 0, 12, seed=k) != run(p08, 0, 12, seed=k) for k in range(10)):
        fail(label, "two calls with the same seed gave different trajectories: draw every random "
                    "number from the rng argument, never from np.random directly.")
    if len({tuple(run(p08, 3, 6, seed=s)) for s in range(20)}) == 1:
        fail(label, "20 different seeds all gave the same trajectory: the actions must be sampled from "
                    "policy[s] with the rng, not always the most likely one.")
    rng = np.random.default_rng(2024)
    firsts = []
    for _ in range(1500):
        try:
            firsts.append(_states(sample_trajectory(mdp, p08, 3, 1, rng), label)[-1])
        except NotImplementedError:
            raise
        except Exception as exc:  # noqa: BLE001
            fail(label, f"sample_trajectory raised {type(exc).__name__}: {exc}.")
    share_right = float(np.mean(np.array(firsts) == 4))
    if abs(share_right - 0.2) < 0.05:
        fail(label, "the robot steps right about 20% of the time under the 0.8-right policy: are the "
                    "action columns swapped?")
    if abs(share_right - 0.8) > 0.05:
        fail(label, "under the 0.8-right policy the share of first steps to the right is off: sample "
                    "the action from policy[s], then the next state from P[s, a].")
    passed(label, "Deterministic cases, reproducibility and the 0.8/0.2 statistics all check out.")


def check_reach_estimate(p_hat, n_robots: int = 2000, horizon: int = 4, start: int = 3) -> None:
    """Check a Monte Carlo estimate of P(at the dock within ``horizon`` steps from ``start``)."""
    label = "Exercise 2.3 (p_hat)"
    require(p_hat, label)
    x = _as_number(p_hat, label)
    if not 0.0 <= x <= 1.0:
        fail(label, "a probability lies between 0 and 1.")
    if abs(x * n_robots - round(x * n_robots)) > 1e-6:
        fail(label, f"p_hat should be the fraction of your {n_robots} sampled robots that reached the dock.")
    mdp = hallway()
    exact = reach_probability(mdp, right_left_policy(mdp), start, horizon)
    if abs(x - exact) <= 0.03:
        std_err = (exact * (1 - exact) / n_robots) ** 0.5
        passed(label, f"The exact probability is {exact:.4f}; your estimate is off by {abs(x - exact):.4f}, "
                      f"about {abs(x - exact) / std_err:.1f} standard errors of a {n_robots}-robot average.")
        return
    if abs(x - reach_probability(mdp, right_left_policy(mdp), start, horizon - 1)) <= 0.03:
        fail(label, "that looks like the estimate for one step fewer: did your horizon stop early?")
    if abs(x - reach_probability(mdp, right_left_policy(mdp, 0.2), start, horizon)) <= 0.03:
        fail(label, "that looks like the policy with left and right swapped.")
    fail(label, "your estimate is too far from the exact probability for sampling noise: count a robot "
                "when its trajectory ends on the dock within the horizon.")


def check_quiz(choice) -> None:
    """The chapter question: two robots, one stochastic policy, same start."""
    check_choice(
        choice, label="Chapter 2 question", answer="80e24f9eebe3cd90",
        hints={"a": "the policy is stochastic: the same state gives the same probabilities, not the same action.",
               "b": "once on the dock nothing changes any more; the differences, if any, come earlier.",
               "d": "a step left only delays the robot: from tile 2 it can still come back and reach the dock."},
        explanation="Each step draws a fresh random action, so the two lives can split from the very "
                    "first step. What they share is the distribution: over many robots, the same "
                    "fraction steps right on tile 3, and the same fraction reaches the dock in time.")

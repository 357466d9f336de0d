"""Self-checks of chapter 4 (value functions): the Monte Carlo estimate and the chapter question.

A failing check names the likely mistake; no message contains an expected value.
"""

from __future__ import annotations

import math

import numpy as np

from ..evaluation import evaluate_exact, policy_reward, return_variance
from ..mdp import hallway, lean_toward_dock, toward_dock
from . import check_personal, Mistake, as_number, call_student, check_choice, fail, passed, require

__all__ = ["check_mc_value", "check_quiz", "FORBIDDEN_MODULES", "check_my_chain"]

#: Library modules a Monte Carlo answer must not call (rollout and discounted_return are allowed).
FORBIDDEN_MODULES = ("lecture5.evaluation",)

_N_EPISODES = 1000
_N_SE = 5.0  # a correct estimate lands within 5 standard errors except with probability < 1e-6

_QUIZ = "24f2fdcc34785f57"
_QUIZ_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "V^π(s) looks only forward: it is the expected return from s on. What happened before the robot "
         "reached s is not part of it.",
    "b": "Right. V^π(s) is the expected return if the robot keeps acting by π from s. The MDP and γ are the "
         "same, so only the policies can differ: under 'stay put' every hallway tile is worth 0, under "
         "'toward the dock' the same tiles are worth a lot. A tile on its own has no value.",
    "c": "Discounting counts from the moment the robot stands on s, whatever the start of the episode; the "
         "value of s does not depend on where the episode began.",
    "d": "An expectation is a fixed number, and evaluate_exact solves a linear system for it: no sampling, no "
         "chance. Sampled estimates vary, exact values do not.",
}


def check_quiz(answer) -> None:
    """Chapter 4 question: why the value function carries a superscript π."""
    check_choice(answer, label="Chapter 4 question", answer=_QUIZ, feedback=_QUIZ_FEEDBACK)


def _estimate(label, mc_value, mdp, policy, start, gamma, n, seed):
    what = f"mc_value(mdp, policy, start={start}, gamma={gamma}, n_episodes={n}, rng=...)"
    out = call_student(label, mc_value, mdp, policy, start, gamma, n, np.random.default_rng(seed), what=what)
    return as_number(label, out, what, meaning="the average of the sampled returns")


def _mistakes(mdp, policy, start, gamma):
    """Values that typical wrong estimates approach, each with its hint."""
    exact = evaluate_exact(mdp, policy, gamma)[start]
    return [
        Mistake("your estimate looks like the average of the *first* reward only. Add up the discounted "
                "rewards of the whole episode.", lambda: policy_reward(mdp, policy)[start]),
        Mistake("your estimate matches the policy 'always step right', not the stochastic policy you were "
                "given. Draw each action from policy[s] (or use l5.rollout with it).",
                lambda: evaluate_exact(mdp, toward_dock(mdp), gamma)[start]),
        Mistake("your estimate looks undiscounted. Weight the reward of step t by γ^t.",
                lambda: evaluate_exact(mdp, policy, 1.0)[start]),
        Mistake("your estimate is off by about a factor of γ: the first reward of an episode gets weight "
                "γ^0 = 1.", lambda: gamma * exact),
    ]


def _diagnose(label, est, mdp, policy, start, gamma, n):
    """``(exact, standard error)`` if ``est`` is within _N_SE standard errors of V^π(start); else a hint."""
    exact = evaluate_exact(mdp, policy, gamma)[start]
    se = math.sqrt(return_variance(mdp, policy, gamma)[start] / n)
    if abs(est - exact) <= _N_SE * se:
        return exact, se
    where = f"from tile {start} at γ = {gamma}"
    bound = float(np.max(np.abs(mdp.R))) / (1.0 - gamma) if gamma < 1 else math.inf
    if abs(est) > bound:
        fail(label, f"{where}: your estimate is larger than any single return can be. Did you reset the "
                    "return to 0 at the start of every episode?")
    nearest = min(_mistakes(mdp, policy, start, gamma), key=lambda m: abs(est - m.compute()))
    if abs(est - nearest.compute()) <= _N_SE * max(se, 1e-3):
        fail(label, f"{where}: {nearest.hint}")
    fail(label, f"{where}: your estimate is more than {_N_SE:g} standard errors away from V^π(s). Check "
                "that each episode starts at `start`, runs until the dock (or `horizon` steps), and "
                "that you average the discounted returns of all episodes.")


def check_mc_value(mc_value) -> None:
    """Check ``mc_value(mdp, policy, start, gamma, n_episodes, rng)`` against the exact V^π."""
    label = "Exercise 4.1"
    require(mc_value, label)
    mdp = hallway()
    policy = lean_toward_dock(mdp, 0.8)
    lines = []
    for start, gamma, seed in ((1, 0.9, 11), (4, 0.8, 12)):
        est = _estimate(label, mc_value, mdp, policy, start, gamma, _N_EPISODES, seed)
        exact, se = _diagnose(label, est, mdp, policy, start, gamma, _N_EPISODES)
        lines.append(f"tile {start}, γ = {gamma}: your estimate {est:.4f}, exact V^π {exact:.4f} "
                     f"({(est - exact) / se:+.1f} standard errors)")
    a, b, c = (_estimate(label, mc_value, mdp, policy, 1, 0.9, 200, seed) for seed in (5, 5, 6))
    if a != b:
        fail(label, "two calls with generators seeded alike gave different estimates: draw every random "
                    "number from the `rng` you are given (not from np.random or a new generator).")
    if a == c:
        fail(label, "your estimate does not change with the random seed: it must be an average of "
                    "*sampled* returns, drawn with `rng`.")
    call_student(label, mc_value, mdp, policy, 1, 0.9, 20, np.random.default_rng(0), what="mc_value",
                 modules=FORBIDDEN_MODULES, advice="estimate the value by sampling (l5.rollout is allowed).")
    passed(label, "\n  " + "\n  ".join(lines))

# ---------------------------------------------------------------------------
# Exercise 4.2: now yours -- the value of A on the student's own chain.

def _chain(n):
    return n.r_A + n.gamma * n.r_B + n.gamma ** 2 * n.r_C


_CHAIN_MISTAKES = [
    ("You added the rewards without discounting: the reward collected t steps from A is weighted by γ^t.",
     lambda n: n.r_A + n.r_B + n.r_C),
    ("Off by a factor of γ: A's own reward is collected now, with weight γ^0 = 1.",
     lambda n: n.gamma * _chain(n)),
    ("C's reward comes two steps after A's: its weight is γ², not γ.",
     lambda n: n.r_A + n.gamma * n.r_B + n.gamma * n.r_C),
    ("You left out a reward: V(A) collects the rewards of A, B and C on the way to the end.",
     lambda n: n.r_A + n.gamma * n.r_B),
    ("You left out A's own reward: the value of A starts with what the robot collects in A.",
     lambda n: n.gamma * n.r_B + n.gamma ** 2 * n.r_C),
]


def check_my_chain(V_A_mine) -> None:
    """Now yours: V^π(A) of the student's own chain A → B → C → end (3 decimals)."""
    check_personal(V_A_mine, label="Exercise 4.2", item="chain", answer=_chain, mistakes=_CHAIN_MISTAKES,
                   otherwise="Follow the chain from A and weight the reward collected t steps later by γ^t; "
                             "the check compares to 3 decimals.",
                   explanation="The policy and the moves are certain here, so the value is one return.")

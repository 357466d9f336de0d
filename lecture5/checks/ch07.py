"""Self-checks of chapter 7 (not i.i.d.: the cliff walk).

Each check passes, or raises :class:`~lecture5.checks.CheckFailed` with a hint
naming the likely mistake. No message contains an expected value.
"""

from __future__ import annotations

import math

import numpy as np

from . import check_choice, fail, passed, require
from .ch06 import _as_array, call_student

__all__ = ["check_fraction_outside", "check_mean_fraction", "check_quiz",
           "MEAN_FRACTION_EPSILON", "MEAN_FRACTION_SEEDS"]

#: Exercise 7.2 averages over the seeds 0..MEAN_FRACTION_SEEDS−1 at this ε.
MEAN_FRACTION_EPSILON = 0.1
MEAN_FRACTION_SEEDS = 50

# ---------------------------------------------------------------------------
# Exercise 7.1: fraction_outside_band(offsets, low, high).

_CASES = [
    ([0.0, 0.1, 0.2, 0.3], -0.5, 0.5),
    ([0.0, 0.6, -0.7, 0.2, 2.1], -0.5, 0.5),
    ([-0.45, 0.3, 0.41, -0.46, 0.0, 0.35, -0.42], -0.45, 0.4),   # asymmetric band, a value on an edge
    ([1.0, 1.5, -2.0], -0.5, 0.5),
]


def _fraction(values, low, high):
    return sum(1 for y in values if y < low or y > high) / len(values)


def check_fraction_outside(fraction_outside_band) -> None:
    """Exercise 7.1: the fraction of offsets strictly below ``low`` or strictly above ``high``."""
    label = "Exercise 7.1"
    for values, low, high in _CASES:
        arr = np.array(values)
        raw = call_student(label, fraction_outside_band, arr.copy(), low, high, what="fraction_outside_band")
        out = _as_array(label, raw, "fraction_outside_band")
        if out.size != 1:
            fail(label, f"fraction_outside_band returned {out.size} numbers; return one number, the fraction "
                        "of all steps that are outside the band.")
        x, ref = float(out.ravel()[0]), _fraction(values, low, high)
        if abs(x - ref) < 1e-9:
            continue
        if abs(x - (1.0 - ref)) < 1e-9:
            fail(label, "You returned the fraction *inside* the band; the question asks for outside.")
        if abs(x - ref * len(values)) < 1e-9 and len(values) > 1:
            fail(label, "That is a count of steps: divide by the number of steps to get a fraction.")
        if abs(x - 100.0 * ref) < 1e-7:
            fail(label, "That looks like a percentage; return a fraction between 0 and 1.")
        if abs(x - _fraction([abs(y) for y in values], -math.inf, high)) < 1e-9:
            fail(label, "The band need not be symmetric about 0: compare each offset with low and with high "
                        "separately, not |offset| with high.")
        if abs(x - sum(1 for y in values if y <= low or y >= high) / len(values)) < 1e-9:
            fail(label, "An offset exactly on an edge of the band counts as inside: use < low and > high.")
        fail(label, "Count the offsets below low or above high, and divide by the number of offsets.")
    passed(label, "Your function measures the time spent outside the band.")


# ---------------------------------------------------------------------------
# Exercise 7.2: mean_fraction_outside, a number.

def _fractions(policy, start=1):
    from ..cliffwalk import fraction_outside, make_world, run_episode

    world = make_world(0)
    out = []
    for seed in range(MEAN_FRACTION_SEEDS):
        ep = run_episode(world, MEAN_FRACTION_EPSILON, seed=seed, policy=policy)
        out.append(fraction_outside(ep.offsets[start:], world.band))
    return np.array(out)


def check_mean_fraction(value) -> None:
    """Exercise 7.2: the mean, over seeds 0..49 at ε = 0.1, of the clean clone's fraction outside the band."""
    label = "Exercise 7.2"
    require(value, label)
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        fail(label, f"expected a single number, got {type(value).__name__}.")
    x = float(value)
    if not math.isfinite(x):
        fail(label, "expected a finite number.")
    clone = _fractions("clone")

    def near(y, tol=1e-6):
        return abs(x - y) <= tol

    if near(float(clone.mean())):
        passed(label, "Most of the clone's time is spent off the demonstrated band once ε is 0.1.")
        return
    if near(float(_fractions("recovery").mean())):
        fail(label, "That is the clone trained on demonstrations with recoveries; this exercise is about "
                    "world.w_clone, the clone fit on clean demos (policy='clone').")
    if near(float(_fractions("expert").mean())):
        fail(label, "That is the expert's fraction; run the clean clone (policy='clone').")
    if near(float(clone[0])) or near(float(clone[-1])):
        fail(label, "That is a single episode; average over the 50 seeds 0, 1, ..., 49.")
    if near(float(_fractions("clone", start=0).mean())):
        fail(label, "Leave out the start state s_0 (it is placed, not chosen by the policy): use "
                    "episode.offsets[1:].")
    if near(100.0 * float(clone.mean()), 1e-4):
        fail(label, "That looks like a percentage; give the fraction between 0 and 1.")
    if near(1.0 - float(clone.mean())):
        fail(label, "That is the fraction inside the band.")
    fail(label, f"Loop over seed = 0..{MEAN_FRACTION_SEEDS - 1}, run the clone at ε = {MEAN_FRACTION_EPSILON} "
                "with l5.cliffwalk.run_episode, apply your function to offsets[1:], and average.")


# ---------------------------------------------------------------------------
# Chapter question.

_QUIZ = "fdeae43939c049bb"  # answer_hash of the right letter
_QUIZ_HINTS = {
    "a": "A perfect expert makes it worse, not better: its demonstrations never leave the band, so the clone "
         "sees no recoveries. The broken assumption is about where the data come from.",
    "b": "A richer model would fit the expert better where there are data, but off the band there are no "
         "data to fit; the same failure happens with any function class.",
    "c": "The lane world is Markov: the next state depends only on the current state and action. The "
         "assumption that breaks belongs to supervised learning, not to the MDP.",
}
_QUIZ_EXPLANATION = (
    "Supervised learning promises good test error when test inputs are drawn independently from the same "
    "distribution as the training inputs. In BC the training states come from the expert, but at test time "
    "the clone's own actions choose the next state: states are neither independent (each depends on the "
    "last action) nor drawn from the expert's distribution, and every mistake shifts them further away.")


def check_quiz(answer) -> None:
    """Chapter 7 question: which assumption of supervised learning breaks, and why."""
    check_choice(answer, label="Chapter 7 question", answer=_QUIZ, hints=_QUIZ_HINTS,
                 explanation=_QUIZ_EXPLANATION)

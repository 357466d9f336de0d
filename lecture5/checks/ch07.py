"""Self-checks of chapter 7 (not i.i.d.: the cliff walk).

Each check passes, or raises :class:`~lecture5.checks.CheckFailed` with a hint
naming the likely mistake. No message contains an expected value.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np

from ..lane import fraction_outside, make_world, run_episode
from . import Case, Library, Mistake, as_number, check_choice, check_function, check_value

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


_FRACTION_MISTAKES = [
    Mistake("You returned the fraction *inside* the band; the question asks for outside.",
            lambda y, lo, hi: 1.0 - _fraction(y, lo, hi)),
    Mistake("That is a count of steps: divide by the number of steps to get a fraction.",
            lambda y, lo, hi: _fraction(y, lo, hi) * len(y) if len(y) > 1 else None),
    Mistake("That looks like a percentage; return a fraction between 0 and 1.",
            lambda y, lo, hi: 100.0 * _fraction(y, lo, hi)),
    Mistake("The band need not be symmetric about 0: compare each offset with low and with high separately, "
            "not |offset| with high.", lambda y, lo, hi: _fraction([abs(v) for v in y], -math.inf, hi)),
    Mistake("An offset exactly on an edge of the band counts as inside: use < low and > high.",
            lambda y, lo, hi: sum(1 for v in y if v <= lo or v >= hi) / len(y)),
]


def check_fraction_outside(fraction_outside_band) -> None:
    """Exercise 7.1: the fraction of offsets strictly below ``low`` or strictly above ``high``."""
    check_function(
        "Exercise 7.1", fraction_outside_band, name="fraction_outside_band",
        cases=[Case("fraction_outside_band", (np.array(v), lo, hi), prefix="") for v, lo, hi in _CASES],
        reference=_fraction, mistakes=_FRACTION_MISTAKES,
        convert=partial(as_number, meaning="the fraction of all steps that are outside the band"),
        otherwise="Count the offsets below low or above high, and divide by the number of offsets.",
        library=Library(advice="write it with numpy only, that is the exercise."),
        success="Your function measures the time spent outside the band.")


# ---------------------------------------------------------------------------
# Exercise 7.2: mean_fraction_outside, a number.

def _fractions(policy, start=1):
    world = make_world(0)
    out = []
    for seed in range(MEAN_FRACTION_SEEDS):
        ep = run_episode(world, MEAN_FRACTION_EPSILON, seed=seed, policy=policy)
        out.append(fraction_outside(ep.offsets[start:], world.band))
    return np.array(out)


def _near(x, y, tol=1e-6):
    return abs(x - y) <= tol


def check_mean_fraction(value) -> None:
    """Exercise 7.2: the mean, over seeds 0..49 at ε = 0.1, of the clean clone's fraction outside the band."""
    clone = _fractions("clone")
    mean = float(clone.mean())
    check_value(
        "Exercise 7.2", value, convert=as_number, compare=_near,
        answers=[(lambda: mean, "Most of the clone's time is spent off the demonstrated band once ε is 0.1.")],
        mistakes=[
            Mistake("That is the clone trained on demonstrations with recoveries; this exercise is about "
                    "world.w_clone, the clone fit on clean demos (policy='clone').",
                    lambda: float(_fractions("recovery").mean())),
            Mistake("That is the expert's fraction; run the clean clone (policy='clone').",
                    lambda: float(_fractions("expert").mean())),
            Mistake("That is a single episode; average over the 50 seeds 0, 1, ..., 49.",
                    test=lambda x: _near(x, float(clone[0])) or _near(x, float(clone[-1]))),
            Mistake("Leave out the start state s_0 (it is placed, not chosen by the policy): use "
                    "episode.offsets[1:].", lambda: float(_fractions("clone", start=0).mean())),
            Mistake("That looks like a percentage; give the fraction between 0 and 1.",
                    test=lambda x: _near(x, 100.0 * mean, 1e-4)),
            Mistake("That is the fraction inside the band.", lambda: 1.0 - mean),
        ],
        otherwise=f"Loop over seed = 0..{MEAN_FRACTION_SEEDS - 1}, run the clone at ε = {MEAN_FRACTION_EPSILON} "
                  "with l5.lane.run_episode, apply your function to offsets[1:], and average.")


# ---------------------------------------------------------------------------
# Chapter question.

_QUIZ = "30d09b59f1cdba0c"  # answer_hash of the right letter
_QUIZ_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "A perfect expert makes it worse, not better: its demonstrations never leave the band, so the "
         "clone sees no recoveries. The broken assumption is about where the data come from.",
    "b": "A richer model would fit the expert better where there are data, but off the band there are no "
         "data to fit; the same failure happens with any function class.",
    "c": "The lane world is Markov: the next state depends only on the current state and action. The "
         "assumption that breaks belongs to supervised learning, not to the MDP.",
    "d": "Supervised learning promises good test error when test inputs are drawn independently from the "
         "same distribution as the training inputs. In BC the training states come from the expert, but at "
         "test time the clone's own actions choose the next state: states are neither independent (each "
         "depends on the last action) nor drawn from the expert's distribution, and every mistake shifts "
         "them further away.",
}


def check_quiz(answer) -> None:
    """Chapter 7 question: which assumption of supervised learning breaks, and why."""
    check_choice(answer, label="Chapter 7 question", answer=_QUIZ, feedback=_QUIZ_FEEDBACK)

"""Self-checks of chapter 7 (not i.i.d.: the cliff walk).

Each check passes, or raises :class:`~lecture5.checks.CheckFailed` with a hint
naming the likely mistake. No message contains an expected value.
"""

from __future__ import annotations

import numpy as np

from ..cloning import lane_features
from ..cliffwalk import fraction_outside, kick_schedule, make_world, rollout_offsets
from ..lane import LanePolicy, lane_step
from . import Mistake, as_number, check_choice, check_prediction as commit_check, check_value

__all__ = ["check_prediction", "check_mean_fraction", "check_quiz",
           "MEAN_FRACTION_EPSILON", "MEAN_FRACTION_SEEDS"]

#: Exercise 7.1 averages over the seeds 0..MEAN_FRACTION_SEEDS−1 at this ε.
MEAN_FRACTION_EPSILON = 0.1
MEAN_FRACTION_SEEDS = 50

# ---------------------------------------------------------------------------
# Prediction 7: a prediction of Exercise 7.1's measurement, before it is made.

_PREDICTION = "f51bfffc6a743e72"  # answer_hash of the right letter
_PREDICTION_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "Inside the band the clone does steer like the expert, but the kicks do not keep it there: once a "
         "few of them push it past the lane edge, the expert cancels the shoulder's outward pull and the "
         "clone does not. Follow the vermilion path in Simulation 5 after it leaves the band.",
    "b": "Steering back needs what the clone never saw: beyond the lane edge the shoulder pulls outward "
         "harder than the straight-line clone steers back (chapter 6's last figure). In Simulation 5, how "
         "often does the vermilion dot return once it is well past the edge?",
    "c": "A few kicks to the same side take the clone past the lane edge, usually long before step 200; "
         "there it under-steers against the shoulder, slides to the edge of the road and stays outside "
         "for the rest of the drive. The time before the first exit is short, the time after it long.",
    "d": "One kick lasts one step and is absorbed inside the band, by the clone as by the expert. Try "
         "ε = 0.1 in Simulation 5 on a few seeds: for how many steps does the clone usually stay in the "
         "band before it first leaves?",
}


def check_prediction(answer) -> None:
    """Prediction 7: a prediction of the clone's mean fraction of steps outside the band at ε = 0.1."""
    commit_check(answer, label="Prediction 7", answer=_PREDICTION, feedback=_PREDICTION_FEEDBACK)


# ---------------------------------------------------------------------------
# Exercise 7.1: mean_fraction_outside, a number.

def _kicks():
    """The kicks of ``run_episode`` for the seeds 0..MEAN_FRACTION_SEEDS−1, one row per seed."""
    return np.array([kick_schedule(MEAN_FRACTION_EPSILON, rng=np.random.default_rng(seed))
                     for seed in range(MEAN_FRACTION_SEEDS)])


def _fractions(policy, start=1):
    world = make_world(0)
    offsets, _ = rollout_offsets(world.policy(policy), _kicks())   # run_episode of every seed, as one batch
    return np.array([fraction_outside(y[start:], world.band) for y in offsets])


def _teammate_fractions():
    """What the notebook's ``teammate_fraction`` measures: the clone steered, at every step, from the
    expert's state of that step (one step of the clone from d_π*, never its own drive)."""
    world = make_world(0)
    out = []
    every_kick = _kicks()
    for kicks, ys, ths in zip(every_kick, *rollout_offsets(LanePolicy.expert(), every_kick)):
        S = np.column_stack([ys[:-1], ths[:-1]])
        nxt = lane_step(S, lane_features(S) @ world.w_clone + kicks)
        out.append(fraction_outside(nxt[:, 0], world.band))
    return np.array(out)


def _near(x, y, tol=1e-6):
    return abs(x - y) <= tol


def check_mean_fraction(value) -> None:
    """Exercise 7.1: the mean, over seeds 0..49 at ε = 0.1, of the clean clone's fraction outside the band."""
    clone = _fractions("clone")
    mean = float(clone.mean())
    check_value(
        "Exercise 7.1", value, convert=as_number, compare=_near,
        answers=[(lambda: mean, "Driving on its own states (d_πθ), the clone spends most of its time off the "
                                "demonstrated band at ε = 0.1, far more than the teammate's loop, which only "
                                "ever asked it about the expert's states (d_π*), suggested.")],
        mistakes=[
            Mistake("That is the teammate's number, and it is close to what the expert itself scores under "
                    "these kicks. In their loop, which state does the clone steer from at each step, and "
                    "whose actions produced that state?",
                    lambda: float(_teammate_fractions().mean())),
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
        otherwise=f"Fix teammate_fraction so that the clone steers from its own state, run it for seed = "
                  f"0..{MEAN_FRACTION_SEEDS - 1} at ε = {MEAN_FRACTION_EPSILON}, and average the fractions.")


# ---------------------------------------------------------------------------
# Chapter question.

_QUIZ = "30d09b59f1cdba0c"  # answer_hash of the right letter
_QUIZ_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "Snapshots from different drives are independent, and even whole correlated drives did no harm in "
         "chapter 6: least squares recovered the expert's rule from them. What differs between training and "
         "test is which states are visited.",
    "b": "More snapshots of the same kind fill in the expert's own states ever more densely, but the clone's "
         "slips still take it where no snapshot was taken.",
    "c": "The lane world is Markov: the next state depends only on the current state and action, so a clone "
         "that sees the present state is given all it needs. The broken assumption belongs to supervised "
         "learning, not to the MDP.",
    "d": "Right. Independence was repaired, but the guarantee also needs the test inputs to come from the "
         "training distribution. The snapshots follow the expert's state distribution d_π*; in closed loop "
         "the clone's own actions choose its states, so it is tested on d_πθ, and every slip it does not "
         "correct moves d_πθ further from d_π*.",
}


def check_quiz(answer) -> None:
    """Chapter 7 question: which assumption of supervised learning breaks, and why."""
    check_choice(answer, label="Chapter 7 question", answer=_QUIZ, feedback=_QUIZ_FEEDBACK)

"""Self-checks of chapter 3 (discounted return).

Each check passes, or raises :class:`~lecture5.checks.CheckFailed` with a hint
naming the likely mistake. No message contains an expected value.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from . import check_personal, Case, Library, Mistake, as_number, check_choice, check_function, check_number

__all__ = ["check_hand_return", "check_return_function", "check_quiz", "check_my_return"]

# answer_hash values (3 decimals) of the hand computation and of its typical mistakes.
_HAND_RETURN = "431e8380d7299429"
_HAND_HINTS = {
    "8c9615d85878dafd": "That is the plain sum of the rewards: each reward r_t must first be multiplied by γ^t.",
    "0fbe8b4b07afaa11": "Off by a factor of γ: did your exponent start at 1? The first reward is not discounted (γ^0 = 1).",
    "3aa93c8e90e3b6b9": "You discounted the dock's reward but not the step costs: every reward r_t gets its own γ^t.",
    "ea3c43da7fac4342": "The dock's reward is r_3, so its weight is γ^3, not γ^4: count t from 0.",
    "959550be11f229c7": "You kept only the dock's reward; the three step costs count too.",
    "2c83536e7fb72e69": "You gave the largest weight to the last reward. r_0 (the first) is weighted by γ^0 = 1.",
    "7c102ae3df67a40c": "Check the signs: the step costs are negative rewards (−0.1).",
    "ba3aef44f6f25051": "You left out the dock's +1.0, which arrives as the fourth reward.",
}

_QUIZ = "92026fa23494898c"
_QUIZ_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "Both sums are endless streams of +1: each of them is +∞, and ∞ − ∞ is not 2. Bounded rewards "
         "do not make an endless undiscounted sum finite.",
    "b": "Each reward is bounded, but there are infinitely many of them: at γ = 1 the sum of +1s grows "
         "without limit. A bound r_max / (1 − γ) exists only for γ < 1.",
    "c": "Right. At γ = 1 both sums of endless +1s are +∞, so the return cannot rank them, although X is "
         "at least as good at every step. For γ < 1 every return is at most r_max / (1 − γ) in size, and "
         "the two differ only at step 0, where the weight is γ⁰ = 1: X − Y = 1 − (−1) = 2.",
    "d": "At γ = 1 every step weighs the same, but Y's later rewards are the same as X's later rewards; "
         "Y's step 0 is worse and nothing makes it up. The trouble is that both sums are infinite.",
}


def check_hand_return(G_by_hand) -> None:
    """Check the hand-computed return of (−0.1, −0.1, −0.1, +1.0) at γ = 0.9 (3 decimals)."""
    check_number(G_by_hand, label="Exercise 3.1", answer=_HAND_RETURN, hints=_HAND_HINTS,
                 otherwise="Weight each reward by γ^t with t = 0, 1, 2, 3, add the four products, and round "
                           "to 3 decimals.",
                 explanation="The dock's +1.0 counts for only 0.9³ of itself: it arrives three steps late.")


def check_quiz(answer) -> None:
    """Chapter 3 question: why γ < 1 is needed for an infinite horizon."""
    check_choice(answer, label="Chapter 3 question", answer=_QUIZ, feedback=_QUIZ_FEEDBACK)


# ---------------------------------------------------------------------------
# Exercise 3.2: discounted_return(rewards, gamma).

_CASES = [
    ([1.0, -2.0, 3.0, 0.5], 0.7),
    ([0.2, 0.0, -1.0, 2.0, 0.4], 0.5),
    ([5.0], 0.3),
    ([-1.0, 4.0, 0.25], 0.95),
]


def _weighted(rewards, weights):
    return float(sum(w * r for w, r in zip(weights, rewards)))


#: What typical wrong implementations return, each with its hint.
_MISTAKES = [
    Mistake("Off by a factor of γ: did your exponent start at 1 (γ^(t+1))? The first reward gets γ^0 = 1.",
            lambda r, g: _weighted(r, [g ** (t + 1) for t in range(len(r))])),
    Mistake("The weights run the wrong way: r_0, the first reward, gets weight γ^0 = 1 and the last reward the "
            "smallest weight. Did you reverse the list, or count the exponents down from the end?",
            lambda r, g: _weighted(list(r)[::-1], [g ** t for t in range(len(r))])),
    Mistake("You added the rewards without discounting: multiply r_t by γ^t before adding.",
            lambda r, g: float(sum(r))),
    Mistake("You multiplied by γ·t; the weight is the power γ^t (gamma ** t).",
            lambda r, g: _weighted(r, [g * t for t in range(len(r))])),
    Mistake("Only the last reward is discounted; every reward r_t gets its own weight γ^t.",
            lambda r, g: _weighted(r, [1.0] * (len(r) - 1) + [g ** (len(r) - 1)])),
    Mistake("The first reward r_0 is missing from your sum: does your loop start at 1?",
            lambda r, g: _weighted(r[1:], [g ** t for t in range(1, len(r))])),
    Mistake("The last reward is missing from your sum: does your loop stop one step early?",
            lambda r, g: _weighted(r[:-1], [g ** t for t in range(len(r) - 1)])),
    Mistake("your result has the wrong sign.", lambda r, g: -_weighted(r, [g ** t for t in range(len(r))])),
]


def _case(rewards, gamma, otherwise=None, shown=None):
    name = f"discounted_return({shown or rewards}, {gamma})"
    return Case(name, (rewards, gamma), otherwise=otherwise, prefix=None if otherwise is None else f"{name} ")


def check_return_function(discounted_return) -> None:
    """Check ``discounted_return(rewards, gamma)`` = Σ_t γ^t r_t on several cases, and diagnose mistakes."""
    check_function(
        "Exercise 3.2", discounted_return, name="discounted_return", reference=lambda r, g: _weighted(r, [g ** t for t in range(len(r))]),
        mistakes=_MISTAKES,
        cases=[_case(r, g) for r, g in _CASES] + [
            _case([], 0.9, "should be 0: an empty sum is zero."),
            _case(np.array(_CASES[0][0]), 0.7, "differs from the same rewards given as a list: treat any "
                  "sequence alike.", shown=f"np.array({_CASES[0][0]})")],
        convert=partial(as_number, meaning="the sum Σ γ^t r_t, not the list of discounted rewards"),
        otherwise="your result is not Σ_t γ^t r_t. Write out the weights γ^0, γ^1, ... next to the rewards "
                  "and check each product.",
        library=Library(advice="write the sum yourself.", case=_case([1.0, 2.0, 3.0], 0.5)),
        success="Σ_t γ^t r_t on every case, including the empty episode and numpy input.")

# ---------------------------------------------------------------------------
# Exercise 3.3: now yours -- the return of the student's own corridor.

def _corridor(n, first=0, dock_power=None, cost=None):
    cost = n.step_cost if cost is None else cost
    power = n.steps if dock_power is None else dock_power
    return sum(cost * n.gamma ** (t + first) for t in range(n.steps)) + n.dock_reward * n.gamma ** (power + first)


_CORRIDOR_MISTAKES = [
    ("That is the plain sum of the rewards: each reward r_t must first be multiplied by γ^t.",
     lambda n: n.steps * n.step_cost + n.dock_reward),
    ("Off by a factor of γ: did your exponent start at 1? The first reward is not discounted (γ^0 = 1).",
     lambda n: _corridor(n, first=1)),
    ("The dock's reward comes right after the last step cost: its weight is γ^(number of steps), "
     "counting t from 0.", lambda n: _corridor(n, dock_power=n.steps + 1)),
    ("The dock's reward comes right after the last step cost: its weight is γ^(number of steps), "
     "counting t from 0.", lambda n: _corridor(n, dock_power=n.steps - 1)),
    ("You discounted the step costs but not the dock's reward: it arrives last, so it gets the "
     "smallest weight.", lambda n: _corridor(n, dock_power=0) + n.dock_reward * 0),
    ("You kept only the dock's reward; the step costs count too.", lambda n: n.dock_reward * n.gamma ** n.steps),
    ("Check the signs: the step costs are negative rewards.", lambda n: _corridor(n, cost=-n.step_cost)),
]


def check_my_return(G_mine) -> None:
    """Now yours: the discounted return of the student's own corridor (3 decimals)."""
    check_personal(G_mine, label="Exercise 3.3", item="corridor", answer=_corridor, mistakes=_CORRIDOR_MISTAKES,
                   otherwise="List your rewards r_0, r_1, … (the step costs, then the dock's reward), weight "
                             "each by γ^t with t from 0, and add; the check compares to 3 decimals.")

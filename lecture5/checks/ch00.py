"""Self-checks of chapter 0 (the hallway): the trip's score, the break-even discount, the quiz.

Every hint names a likely mistake; none contains the expected value.
"""

from __future__ import annotations

import math

from .. import trips
from . import answer_hash, check_choice, fail, passed, require, _as_number
from ..grading.hidden import library_calls

__all__ = ["check_trip_score", "check_break_even", "check_quiz"]

_CASES = [(0.5, 0), (0.9, 0), (0.99, 0), (0.7, 1), (0.9, 3), (0.3, 4), (1.0, 0), (0.0, 2)]
_TOL = 1e-9


def _close(a, b):
    return abs(a - b) <= _TOL * max(1.0, abs(b))


def _variant(gamma, start, kind):
    """Scores of plausible mistakes, to name the one the student made."""
    r = list(trips.trip_rewards(start))
    if kind == "exponent-from-1":
        return gamma * trips.go_return(gamma, start)
    if kind == "no-discount":
        return sum(r)
    if kind == "ignores-start":
        return trips.go_return(gamma, 0)
    if kind == "arrival-also-costs":
        return trips.go_return(gamma, start) + (-0.1) * gamma ** (len(r) - 1)
    if kind == "one-move-too-many":
        r = [-0.1] + r
    elif kind == "one-move-too-few":
        r = r[1:] if len(r) > 1 else r
    elif kind == "sign":
        return -trips.go_return(gamma, start)
    return sum(gamma ** t * x for t, x in enumerate(r))


_HINTS = {
    "exponent-from-1": "every value is off by a factor of γ: did your exponent start at 1? The first "
                       "reward is collected now, with weight γ⁰ = 1.",
    "no-discount": "your score does not change with γ: each reward r_t must be weighted by γ^t.",
    "ignores-start": "your score is the same from every start tile: the trip from tile `start` has "
                     "fewer moves than the trip from tile 0.",
    "arrival-also-costs": "the move that arrives at the dock pays +1.0 and costs nothing extra: do not "
                          "charge −0.1 for it as well.",
    "one-move-too-many": "one costly move too many: from tile s the robot needs (dock − s) moves, "
                         "and the last of them is the one that pays.",
    "one-move-too-few": "one costly move too few: from tile s the robot needs (dock − s) moves, "
                        "all but the last one cost −0.1.",
    "sign": "the sign is flipped: step costs are negative rewards, the dock's reward is positive.",
}


def check_trip_score(trip_score) -> None:
    """Check ``trip_score(gamma, start=0)`` against the hallway trip on several γ and start tiles."""
    label = "Exercise 0.1 (trip_score)"
    require(trip_score, label)
    if not callable(trip_score):
        fail(label, f"trip_score must be a function, got {type(trip_score).__name__}.")
    _no_library(label, trip_score, 0.9)
    got = {}
    for gamma, start in _CASES:
        try:
            value = trip_score(gamma, start) if start else trip_score(gamma)
        except NotImplementedError:
            raise
        except Exception as exc:  # noqa: BLE001  (report the student's error as a hint)
            fail(label, f"trip_score({gamma}, {start}) raised {type(exc).__name__}: {exc}.")
        got[gamma, start] = _as_number(value, label)
    if all(_close(got[c], trips.go_return(*c)) for c in _CASES):
        passed(label, "Your score matches the hallway on every γ and start tile tried.")
        return
    for kind, hint in _HINTS.items():
        if all(_close(got[c], _variant(*c, kind)) for c in _CASES):
            fail(label, hint)
    bad = next(c for c in _CASES if not _close(got[c], trips.go_return(*c)))
    fail(label, f"trip_score({bad[0]}, start={bad[1]}) is not the trip's discounted score. "
                "List the rewards of that trip, weight the t-th one by γ^t (t from 0), and add them.")


def _no_library(label, func, *args):
    try:
        _, names = library_calls(func, *args)
    except Exception:  # noqa: BLE001  (errors are reported by the cases below)
        return
    if names:
        public = [n for n in names if not n.rsplit(".", 1)[-1].startswith("_")] or names
        fail(label, f"your function calls lecture5's own code ({', '.join(public[:3])}): write the "
                    "computation yourself; the grader gives no points for calling the library.")


_BREAK_EVEN = "a7d59a502df10e44"           # answer_hash of the right value, 3 decimals
_KNOWN = {
    "a20aac0545bb60ec": "that is the break-even of a trip with one more costly move: from tile 0 the "
                        "robot makes 5 moves, and only the first 4 cost.",
    "e128e0c95d139c93": "that is the break-even of the shorter trip from tile 1: this exercise starts on tile 0.",
}
_COARSE = {answer_hash(x) for x in (0.7, 0.71, 0.72, 0.75, 0.8)}


def check_break_even(gamma_break_even) -> None:
    """Check the break-even discount of the trip from tile 0 (to 3 decimals)."""
    label = "Exercise 0.2 (break-even γ)"
    require(gamma_break_even, label)
    x = _as_number(gamma_break_even, label)
    if not 0.0 <= x <= 1.0:
        fail(label, "a discount lies between 0 and 1.")
    h = answer_hash(x)
    if h == _BREAK_EVEN:
        passed(label, "Below this discount the robot should stay put; above it, the trip pays.")
        return
    if h in _KNOWN:
        fail(label, _KNOWN[h])
    score = trips.go_return(x, 0)
    where = ("at your γ the trip still scores below staying put, so the break-even lies higher"
             if score < 0 else "at your γ the trip already scores above staying put, so the break-even lies lower")
    if h in _COARSE:
        fail(label, f"your search looks too coarse for 3 decimals ({where}). Refine the grid or keep bisecting.")
    fail(label, f"{where}. Search for the γ where your trip_score changes sign, to 3 decimals.")


def check_quiz(choice) -> None:
    """The chapter question: why does γ decide whether the trip is worth it?"""
    check_choice(
        choice, label="Chapter 0 question", answer="fe57c7b645c0969b",
        hints={"a": "γ never touches the rewards themselves: each move still costs −0.1.",
               "c": "the discount has no effect on how the robot moves; it only weighs rewards by when they come.",
               "d": "the transition rules are the same for every γ: γ belongs to the objective, not to the world."},
        explanation="The costs arrive first, with weights close to 1; the dock's reward arrives last, "
                    "with the smallest weight γ^T. A small γ shrinks that last reward below the costs, "
                    "a large γ keeps it big enough to outweigh them.")

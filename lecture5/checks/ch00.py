"""Self-checks of chapter 0 (the hallway): the prediction before Simulation 1, the trip's score,
the break-even discount, the quiz.

Every hint names a likely mistake; none contains the expected value.
"""

from __future__ import annotations

from ..returns import go_return, trip_rewards
from . import Case, Mistake, answer_hash, as_number, check_choice, check_prediction as commit_check, check_function, check_number

__all__ = ["check_prediction", "check_trip_score", "check_break_even", "check_quiz"]

def check_prediction(choice) -> None:
    """The prediction before Simulation 1: how the break-even γ moves when the robot starts on tile 3."""
    commit_check(
        choice, label="Prediction 0", answer="681a06dabba47eaa",
        feedback={
            "a": "From tile 3 the trip is one cost, then the dock: its score is −0.1 + γ · 1.0, which turns "
                 "positive as soon as γ passes 0.1. From tile 0 the dock's reward sits behind four costs and "
                 "is shrunk by γ⁴, so it takes far more patience. The fewer discounted steps stand between "
                 "the robot and its reward, the smaller the γ that makes the walk worth it.",
            "b": "discounting never lets a reward add up over time: every extra move in front of the dock "
                 "multiplies its reward by one more factor γ ≤ 1. Count those factors from tile 0 and from "
                 "tile 3.",
            "c": "the step cost and the dock's reward are the same from every tile, but the number of factors "
                 "γ on the dock's reward is not. Write out the score from tile 3 and compare it with the one "
                 "from tile 0.",
            "d": "at γ = 0 only the first reward counts, and from tile 3 that is a step cost of −0.1, so "
                 "staying put still wins there. Only from tile 4, where the first move reaches the dock, does "
                 "the trip pay at every γ."})


_CASES = [(0.5, 0), (0.9, 0), (0.99, 0), (0.7, 1), (0.9, 3), (0.3, 4), (1.0, 0), (0.0, 2)]


def _score(rewards, gamma):
    return sum(gamma ** t * x for t, x in enumerate(rewards))


def _rewards(start):
    return list(trip_rewards(start))


#: What the plausible wrong trip scores give, each with its hint.
_MISTAKES = [
    Mistake("every value is off by a factor of γ: did your exponent start at 1? The first reward is "
            "collected now, with weight γ⁰ = 1.",
            lambda gamma, start=0: gamma * go_return(gamma, start)),
    Mistake("your score does not change with γ: each reward r_t must be weighted by γ^t.",
            lambda gamma, start=0: sum(_rewards(start))),
    Mistake("your score is the same from every start tile: the trip from tile `start` has fewer moves "
            "than the trip from tile 0.", lambda gamma, start=0: go_return(gamma, 0)),
    Mistake("the move that arrives at the dock pays +1.0 and costs nothing extra: do not charge −0.1 for "
            "it as well.",
            lambda gamma, start=0: go_return(gamma, start) - 0.1 * gamma ** (len(_rewards(start)) - 1)),
    Mistake("one costly move too many: from tile s the robot needs (dock − s) moves, and the last of them "
            "is the one that pays.", lambda gamma, start=0: _score([-0.1] + _rewards(start), gamma)),
    Mistake("one costly move too few: from tile s the robot needs (dock − s) moves, all but the last one "
            "cost −0.1.", lambda gamma, start=0: _score(_rewards(start)[1:] or _rewards(start), gamma)),
    Mistake("the sign is flipped: step costs are negative rewards, the dock's reward is positive.",
            lambda gamma, start=0: -go_return(gamma, start)),
]


def check_trip_score(trip_score) -> None:
    """Check ``trip_score(gamma, start=0)`` against the hallway trip on several γ and start tiles."""
    check_function(
        "Exercise 0.1 (trip_score)", trip_score, name="trip_score", reference=go_return,
        cases=[Case(f"trip_score({g}, start={s})" if s else f"trip_score({g})", (g, s) if s else (g,))
               for g, s in _CASES],
        mistakes=_MISTAKES, convert=as_number,
        otherwise="this is not the trip's discounted score. List the rewards of that trip, weight the t-th "
                  "one by γ^t (t from 0), and add them.",
        success="Your score matches the hallway on every γ and start tile tried.")


_BREAK_EVEN = "ed765bb3b3e68db3"           # answer_hash of the right value, 3 decimals
_KNOWN = {
    "4237ed017922e188": "that is the break-even of a trip with one more costly move: from tile 0 the "
                        "robot makes 5 moves, and only the first 4 cost.",
    "34b45ab9bf98ba3a": "that is the break-even of the shorter trip from tile 1: this exercise starts on tile 0.",
}
_BREAK_EVEN_LABEL = "Exercise 0.2 (break-even γ)"
_COARSE = {answer_hash(x, salt=_BREAK_EVEN_LABEL) for x in (0.7, 0.71, 0.72, 0.75, 0.8)}


def _break_even_hint(x) -> str:
    where = ("at your γ the trip still scores below staying put, so the break-even lies higher"
             if go_return(x, 0) < 0 else
             "at your γ the trip already scores above staying put, so the break-even lies lower")
    if answer_hash(x, salt=_BREAK_EVEN_LABEL) in _COARSE:
        return f"your search looks too coarse for 3 decimals ({where}). Refine the grid or keep bisecting."
    return f"{where}. Search for the γ where your trip_score changes sign, to 3 decimals."


def check_break_even(gamma_break_even) -> None:
    """Check the break-even discount of the trip from tile 0 (to 3 decimals)."""
    check_number(gamma_break_even, label=_BREAK_EVEN_LABEL, answer=_BREAK_EVEN, hints=_KNOWN,
                 rules=[Mistake("a discount lies between 0 and 1.", test=lambda x: not 0.0 <= x <= 1.0)],
                 otherwise=_break_even_hint,
                 explanation="Below this discount the robot should stay put; above it, the trip pays.")


def check_quiz(choice) -> None:
    """The chapter question: why does γ decide whether the trip is worth it?"""
    check_choice(
        choice, label="Chapter 0 question", answer="e92e332fff38fb7f",
        feedback={
            "a": "Patience is what γ measures, and a bigger reward needs less of it: at the old break-even γ the "
                 "trip's score was 0, and doubling the last reward makes that score positive.",
            "b": "Right. The costs arrive first, with weights close to 1; the dock's reward arrives last, with "
                 "the smallest weight, one factor γ per earlier move. Doubling it doubles the only positive "
                 "term, so a smaller γ already lifts it above the costs.",
            "c": "The powers of γ are the same, but they multiply rewards of different sizes: the score is "
                 "−0.1·(1 + γ + γ² + γ³) + R·γ⁴, and R moved.",
            "d": "At γ = 0 only the first reward counts, and the first move costs −0.1 whatever the dock pays: "
                 "staying put, at 0, still wins there."})

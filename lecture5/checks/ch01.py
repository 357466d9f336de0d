"""Self-checks of chapter 1 (the MDP tuple): the hallway's P and R by hand, and the quiz.

The check compares the student's arrays with :func:`lecture5.hallway` and names
the kind of difference; it never prints the reference arrays.
"""

from __future__ import annotations

import numpy as np

from ..mdp import LEFT, RIGHT, STAY, hallway
from . import Case, check_choice, check_function, fail

__all__ = ["check_hallway_arrays", "diagnose_hallway_arrays", "check_quiz"]

_LABEL = "Exercise 1.1 (hallway_arrays)"


def diagnose_hallway_arrays(P, R, n_tiles: int) -> str | None:
    """The hint for arrays ``(P, R)`` of the ``n_tiles`` hallway, or ``None`` when they are right."""
    ref = hallway(n_tiles=n_tiles)
    n, dock = n_tiles, n_tiles - 1
    try:
        P = np.asarray(P, dtype=float)
        R = np.asarray(R, dtype=float)
    except (TypeError, ValueError):
        return "P and R must be numeric numpy arrays."
    if P.shape == (n, n, 3):
        return "P has its axes in the wrong order: index it as P[s, a, s_next], shape (S, A, S)."
    if P.shape != (n, 3, n):
        return f"P must have shape (S, A, S) = ({n}, 3, {n}); yours has shape {P.shape}."
    if R.shape == (3, n):
        return "R is transposed: index it as R[s, a], shape (S, A)."
    if R.shape != (n, 3):
        return f"R must have shape (S, A) = ({n}, 3); yours has shape {R.shape}."
    if np.any(P < 0):
        return "P holds probabilities: no entry may be negative."
    sums = P.sum(axis=2)
    if np.abs(sums[dock] - 1).max() > 1e-9 and np.abs(sums[:dock] - 1).max() <= 1e-9:
        return ("the dock's rows of P do not sum to 1: the dock is absorbing, so every action on the "
                "dock must keep the robot there.")
    if abs(sums[0, LEFT] - 1) > 1e-9 and np.abs(np.delete(sums.ravel(), LEFT) - 1).max() <= 1e-9:
        return ("row P[0, left, :] is empty: stepping left on tile 0 bumps the wall and the robot "
                "stays where it is.")
    if np.abs(sums - 1).max() > 1e-9:
        s, a = np.argwhere(np.abs(sums - 1) > 1e-9)[0]
        return f"every row P[s, a, :] must sum to 1; row P[{s}, {a}, :] does not."
    swap = [RIGHT, STAY, LEFT]
    if not np.array_equal(P, ref.P) and np.array_equal(P[:, swap], ref.P):
        return "left and right are swapped: the action order is 0 = left, 1 = stay, 2 = right."
    if not np.array_equal(P[dock], ref.P[dock]):
        return "the dock is absorbing: every action on the dock leaves the robot on the dock."
    if not np.array_equal(P[0, LEFT], ref.P[0, LEFT]):
        return "stepping left on tile 0 bumps the wall: the robot stays on tile 0."
    if not np.array_equal(P, ref.P):
        s, a = np.argwhere(np.abs(P - ref.P).sum(axis=2) > 0)[0]
        return (f"row P[{s}, {a}, :] is wrong: where does action {ref.action_names[a]!r} take the "
                f"robot from tile {s}?")
    if not np.allclose(R, ref.R, atol=1e-9) and np.allclose(R[:, swap], ref.R, atol=1e-9):
        return "left and right are swapped in R: the action order is 0 = left, 1 = stay, 2 = right."
    if np.any(np.abs(R[:dock, STAY]) > 1e-9):
        return "staying put costs nothing in this hallway: R[s, stay] is 0."
    if np.any(np.abs(R[dock]) > 1e-9):
        return "nothing more is earned once on the dock: the dock's row of R is all zeros."
    if abs(R[dock - 1, RIGHT] - ref.R[dock - 1, RIGHT]) > 1e-9:
        return ("check the move that arrives at the dock: it pays the dock's reward (+1.0) instead "
                "of the step cost, and nothing else.")
    if abs(R[0, LEFT] - ref.R[0, LEFT]) > 1e-9:
        return "bumping the wall is still a move: stepping left on tile 0 costs the step cost."
    if not np.allclose(R, ref.R, atol=1e-9):
        s, a = np.argwhere(np.abs(R - ref.R) > 1e-9)[0]
        return f"R[{s}, {a}] is wrong: what does action {ref.action_names[a]!r} on tile {s} earn?"
    return None


def _pair(label, out, what):
    if not isinstance(out, tuple) or len(out) != 2:
        fail(label, "hallway_arrays must return the pair (P, R).")
    return out


def _case(n):
    prefix = "" if n == 4 else f"your 4-tile arrays are right, but for n_tiles = {n}: "
    return Case(f"hallway_arrays({n})", (n,), prefix=prefix,
                judge=lambda out: diagnose_hallway_arrays(*out, n_tiles=n))


def check_hallway_arrays(hallway_arrays) -> None:
    """Check ``hallway_arrays(n_tiles)`` → ``(P, R)`` on 4 tiles, then on other sizes."""
    check_function(_LABEL, hallway_arrays, name="hallway_arrays", cases=[_case(n) for n in (4, 2, 6)],
                   convert=_pair, success="P and R match the hallway for 4 tiles, and for 2 and 6 tiles too.")


def check_quiz(choice) -> None:
    """The chapter question: what is the assumption behind p(s'|s, a)?"""
    check_choice(
        choice, label="Chapter 1 question", answer="e276aa60701eaf59",
        feedback={
            "a": "Fewer data per entry is a real cost of the bigger table, but the question is when the extra "
                 "index carries no information, and that depends on the world, not on the amount of data.",
            "b": "That is the case of a state that is not Markov (chapter 1's slippery floor). When the tile "
                 "already holds everything that matters, the previous tile adds nothing.",
            "c": "Randomness is not the point: p(s'|s,a) is a distribution either way. What matters is whether "
                 "that distribution changes with the tile the robot came from.",
            "d": "Right. The Markov property says p(s' | s, a, s_prev) = p(s' | s, a): the previous tile changes "
                 "no row, so P2 repeats the same row of P for every s_prev. That is what the property buys: "
                 "one row per (state, action) instead of one per history."})

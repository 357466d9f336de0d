"""Self-checks of chapter 1 (the MDP tuple), ``lecture5.checks.ch01``: right answers pass, each plausible mistake gets its own hint,
and no failure message ever contains the expected answer."""

from __future__ import annotations

import numpy as np
import pytest

import lecture5 as l5
from lecture5.checks import ch01
from tests.checks.hints import failure


@pytest.mark.parametrize("check, right", [(ch01.check_quiz, "d")], ids=["ch1"])
def test_quizzes_explain_right_and_hint_wrong(check, right, capsys):
    check(right.upper())
    assert "passed" in capsys.readouterr().out
    hints = set()
    for letter in "abcd".replace(right, ""):
        message = failure(check, letter)
        assert f" {right}." not in message and f"({right})" not in message
        hints.add(message)
    assert len(hints) == 3, "each wrong letter deserves its own hint"


# ---------------------------------------------------------------- chapter 1

def _arrays(n, swap=False, wall=True, absorbing=True, arrive=1.0, stay=0.0, wall_cost=-0.1, size=None):
    n = size or n
    dock = n - 1
    P, R = np.zeros((n, 3, n)), np.zeros((n, 3))
    lo, hi = (2, 0) if swap else (0, 2)
    for s in range(dock):
        if wall or s > 0:
            P[s, lo, max(s - 1, 0)] = 1.0
        P[s, 1, s] = 1.0
        P[s, hi, s + 1] = 1.0
        R[s, lo] = wall_cost if s == 0 else -0.1
        R[s, 1] = stay
        R[s, hi] = arrive if s + 1 == dock else -0.1
    if absorbing:
        P[dock, :, dock] = 1.0
    return P, R


def test_hallway_arrays_pass(capsys):
    ch01.check_hallway_arrays(_arrays)
    assert "passed" in capsys.readouterr().out


@pytest.mark.parametrize("wrong, hint", [
    (lambda n: _arrays(n, swap=True), "left and right are swapped"),
    (lambda n: _arrays(n, wall=False), "bumps the wall"),
    (lambda n: _arrays(n, absorbing=False), "dock is absorbing"),
    (lambda n: _arrays(n, arrive=-0.1), "arrives at the dock"),
    (lambda n: _arrays(n, arrive=0.9), "arrives at the dock"),
    (lambda n: _arrays(n, stay=-0.1), "staying put costs nothing"),
    (lambda n: _arrays(n, wall_cost=0.0), "still a move"),
    (lambda n: _arrays(n, size=4), "4-tile arrays are right"),
    (lambda n: (_arrays(n)[0].transpose(0, 2, 1), _arrays(n)[1]), "wrong order"),
    (lambda n: (_arrays(n)[0], _arrays(n)[1].T), "transposed"),
    (lambda n: (l5.hallway(n).P, l5.hallway(n).R), "calls lecture5's own code"),
    (lambda n: _arrays(n)[0], "the pair (P, R)"),
])
def test_hallway_arrays_name_the_mistake_without_the_arrays(wrong, hint):
    message = failure(ch01.check_hallway_arrays, wrong)
    assert hint in message
    ref = l5.hallway(4)
    assert str(ref.P) not in message and str(ref.R) not in message
    assert "[" not in message.replace("P[", "").replace("R[", ""), "a hint prints an array"


def test_row_sums_are_diagnosed_with_a_dock_row():
    P, R = _arrays(4)
    P[1, 2] = 0.5
    assert "must sum to 1" in ch01.diagnose_hallway_arrays(P, R, 4)
    assert ch01.diagnose_hallway_arrays(*_arrays(5), n_tiles=5) is None

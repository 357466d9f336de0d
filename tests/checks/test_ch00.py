"""Self-checks of chapter 0 (the hallway), ``lecture5.checks.ch00``: right answers pass, each plausible mistake gets its own hint,
and no failure message ever contains the expected answer."""

from __future__ import annotations

import numpy as np
import pytest

import lecture5 as l5
from lecture5.checks import ch00
from tests.checks.hints import assert_hint_hides, failure

BREAK_EVEN = 0.7129474400419801


# ---------------------------------------------------------------- chapter 0

def _trip(rewards_of, power=lambda t: t):
    def trip_score(gamma, start=0):
        return sum(gamma ** power(t) * r for t, r in enumerate(rewards_of(start)))
    return trip_score


def _right(start):
    return [-0.1] * (4 - start) + [1.0]


def test_trip_score_passes_the_right_function(capsys):
    ch00.check_trip_score(_trip(_right))
    assert "passed" in capsys.readouterr().out


@pytest.mark.parametrize("wrong, hint", [
    (_trip(_right, power=lambda t: t + 1), "exponent start at 1"),
    (lambda g, start=0: sum(_right(start)), "does not change with γ"),
    (_trip(lambda s: _right(0)), "same from every start tile"),
    (_trip(lambda s: [-0.1] * (4 - s) + [0.9]), "costs nothing extra"),
    (_trip(lambda s: [-0.1] * (5 - s) + [1.0]), "one costly move too many"),
    (_trip(lambda s: [-0.1] * (3 - s) + [1.0]), "one costly move too few"),
    (lambda g, start=0: -_trip(_right)(g, start), "sign is flipped"),
    (lambda g, start=0: l5.returns.go_return(g, start), "calls lecture5's own code"),
    (lambda g, start=0: "high", "expected a single number"),
    (lambda g, start=0: 1 / 0, "ZeroDivisionError"),
])
def test_trip_score_names_the_mistake(wrong, hint):
    message = failure(ch00.check_trip_score, wrong)
    assert hint in message
    assert_hint_hides(message, *(l5.returns.go_return(gamma, start) for gamma, start in ch00._CASES), allowed=[0.1])


def test_trip_score_blank_is_not_implemented():
    with pytest.raises(NotImplementedError):
        ch00.check_trip_score(None)


def test_break_even_passes_at_3_decimals(capsys):
    ch00.check_break_even(BREAK_EVEN)
    ch00.check_break_even(0.713)
    assert capsys.readouterr().out.count("passed") == 2


@pytest.mark.parametrize("value, hint", [
    (0.806, "one more costly move"), (0.576, "from tile 1"), (0.7, "too coarse"),
    (0.72, "too coarse"), (0.712, "lies higher"), (0.714, "lies lower"), (0.3, "lies higher"),
    (1.5, "between 0 and 1"),
])
def test_break_even_hints_never_reveal_it(value, hint):
    message = failure(ch00.check_break_even, value)
    assert hint in message
    assert_hint_hides(message, BREAK_EVEN, tol=1e-3, allowed=[value])   # not even the bracket 0.712–0.713


def test_the_prediction_explains_without_giving_away_exercise_0_2(capsys):
    """Its explanation (shown once the prediction is right) and hints name no break-even of tile 0."""
    texts = []
    for letter in "abcd":
        ch00.check_prediction(letter)
        texts.append(capsys.readouterr().out)
    for text in texts:
        assert_hint_hides(text, BREAK_EVEN)
    assert "0.1" in texts[0], "the explanation derives the break-even from tile 3"


def test_no_public_function_gives_the_break_even():
    names = [n for n in dir(l5.returns) + dir(l5) if "break" in n.lower() or "root" in n.lower()]
    assert not names


@pytest.mark.parametrize("check, right", [(ch00.check_quiz, "b")], ids=["ch0"])
def test_quizzes_explain_right_and_hint_wrong(check, right, capsys):
    check(right.upper())
    assert "passed" in capsys.readouterr().out
    hints = set()
    for letter in "abcd".replace(right, ""):
        message = failure(check, letter)
        assert f" {right}." not in message and f"({right})" not in message
        hints.add(message)
    assert len(hints) == 3, "each wrong letter deserves its own hint"


def test_trip_domain_break_even_bracket():
    """The trip loses just below the break-even and pays just above it (cross-check of the hash)."""
    assert l5.returns.go_return(BREAK_EVEN - 1e-6) < 0 < l5.returns.go_return(BREAK_EVEN + 1e-6)
    assert l5.returns.compare_trip(BREAK_EVEN - 1e-3).verdict == "stay"
    assert l5.returns.compare_trip(BREAK_EVEN + 1e-3).verdict == "go"
    g = np.linspace(0, 1, 101)
    assert l5.returns.go_return_curve(g) == pytest.approx([l5.returns.go_return(x) for x in g])
    with pytest.raises(ValueError, match=r"start \(a tile before the dock\) must be a state index"):
        l5.returns.trip_rewards(start=5)

"""Self-checks of chapter 3 (the return), ``lecture5.checks.ch03``: right answers pass, typical mistakes get their own hint,
and no failure message ever contains the expected value."""

from __future__ import annotations

import numpy as np
import pytest

import lecture5 as l5
from lecture5 import course, notebook
from lecture5.checks import CheckFailed, answer_hash, ch03
from lecture5._spy import library_calls
from tests.checks.hints import assert_hint_hides, failure


# --------------------------------------------------------------------------- numbers typed by hand

HAND = [
    (ch03.check_hand_return, 0.458, {0.7: "plain sum", 0.412: "exponent start at 1", 0.429: "but not the step costs",
                                     0.385: "γ^3, not γ^4", 0.729: "only the dock", 0.756: "largest weight to the last",
                                     1.0: "signs", -0.271: "left out the dock"}),
]


@pytest.mark.parametrize("check, right, hints", HAND, ids=["G"])
def test_hand_answers_pass_and_typical_mistakes_get_their_hint(check, right, hints, capsys):
    check(right)
    check(right + 0.0004)  # rounds to the same 3 decimals
    assert "passed" in capsys.readouterr().out
    for wrong, words in hints.items():
        message = failure(check, wrong)
        assert words in message, (wrong, message)
        assert_hint_hides(message, right, allowed=[0.1, 0.9, 1.0, 0.0, 0.2, 3, 4])


@pytest.mark.parametrize("check, right", [(c, r) for c, r, _ in HAND], ids=["G"])
def test_no_hand_check_message_reveals_the_answer(check, right):
    for wrong in np.round(np.linspace(-1.0, 2.0, 301), 3):
        if abs(wrong - right) < 5e-4:
            continue
        message = failure(check, float(wrong))
        assert_hint_hides(message, right, allowed=[0.1, 0.9, 1.0, 0.0, 0.2, 3, 4, 0, 1, 2, wrong])


@pytest.mark.parametrize("check", [ch03.check_hand_return])
def test_hand_checks_raise_not_implemented_on_none_and_reject_non_numbers(check):
    with pytest.raises(NotImplementedError):
        check(None)
    assert "single number" in failure(check, "0.458")
    assert "single number" in failure(check, [0.458])


def _hidden_accepts(stem, grade_id, name, value) -> bool:
    """Whether the hidden tests of grade cell ``grade_id`` pass with ``name = value``."""
    cell = notebook.find(notebook.load(course.SOURCE / f"{stem}.ipynb"), grade_id)
    try:
        exec("\n".join(notebook.region_lines(cell.source, notebook.HIDDEN)), {name: value})  # noqa: S102
    except AssertionError:
        return False
    return True


def _self_check_accepts(check, value) -> bool:
    try:
        check(value)
    except CheckFailed:
        return False
    return True


@pytest.mark.parametrize("value", [0.458, 0.4584, 0.45849, 0.4585, 0.4575, 0.45749, 0.4576, 0.459, 0.457,
                                   0.46, np.float64(0.458), "0.458", True, [0.458]])
def test_hand_return_self_check_and_hidden_test_accept_the_same_answers(value, capsys):
    """Exercise 3.1: the hidden test rounds to 3 decimals like the self-check (0.4575, which rounds
    to 0.457, and the string "0.458" used to pass the hidden test's ±0.00051 window on float())."""
    assert _hidden_accepts("03_return", "test-return-hand", "G_by_hand", value) == \
        _self_check_accepts(ch03.check_hand_return, value)


# --------------------------------------------------------------------------- chapter questions

QUIZZES = [(ch03.check_quiz, "c")]


@pytest.mark.parametrize("check, right", QUIZZES, ids=["ch3"])
def test_quiz_explains_once_right_and_hints_without_naming_the_answer(check, right, capsys):
    check(right)
    check(f" ({right.upper()}) ")
    out = capsys.readouterr().out
    assert "passed" in out and len(out) > 60, "the explanation is shown after a right answer"
    for wrong in "abcd".replace(right, ""):
        message = failure(check, wrong)
        assert f"{right})" not in message and f"'{right}'" not in message and f'"{right}"' not in message
        assert "passed" not in message
    assert "one letter" in failure(check, "e")
    with pytest.raises(NotImplementedError):
        check(None)


def test_quiz_answers_are_stored_only_as_hashes():
    assert ch03._QUIZ == answer_hash("c", salt="Chapter 3 question")


# --------------------------------------------------------------------------- exercise 3.2

def _G(rewards, gamma):
    return sum(gamma ** t * r for t, r in enumerate(rewards))


def good_return(rewards, gamma):
    return float(_G(list(rewards), gamma))


WRONG_RETURNS = {
    "factor of γ": lambda r, g: sum(g ** (t + 1) * x for t, x in enumerate(r)),
    "reverse": lambda r, g: _G(list(r)[::-1], g),
    "without discounting": lambda r, g: float(sum(r)),
    "γ·t": lambda r, g: sum(g * t * x for t, x in enumerate(r)),
    "Only the last reward": lambda r, g: sum(list(r)[:-1]) + g ** (len(r) - 1) * list(r)[-1] if len(r) else 0.0,
    "first reward r_0 is missing": lambda r, g: _G(list(r), g) - (r[0] if len(r) else 0.0),
    "stop one step early": lambda r, g: _G(list(r)[:-1], g),
    "count the exponents down": lambda r, g: sum(g ** (len(r) - 1 - t) * x for t, x in enumerate(r)),
    "returned a list": lambda r, g: [g ** t * x for t, x in enumerate(r)],
    "forget the `return`": lambda r, g: None,
    "empty sum is zero": lambda r, g: _G(list(r), g) if len(r) else 1.0,
    "raised IndexError": lambda r, g: r[0] + _G(list(r)[1:], g) * g,
    "calls lecture5's own code": lambda r, g: l5.discounted_return(r, g),
    "wrong sign": lambda r, g: -_G(list(r), g),
}


def test_return_check_passes_a_correct_function_given_lists_or_arrays(capsys):
    ch03.check_return_function(good_return)
    ch03.check_return_function(lambda r, g: float(np.sum(g ** np.arange(len(r)) * np.asarray(r, float))))
    assert "passed" in capsys.readouterr().out


@pytest.mark.parametrize("words", list(WRONG_RETURNS))
def test_return_check_names_the_mistake_and_hides_the_values(words):
    message = failure(ch03.check_return_function, WRONG_RETURNS[words])
    assert words in message, message
    expected = [_G(r, g) for r, g in ch03._CASES]
    inputs = [x for r, g in ch03._CASES for x in r + [g]] + [0.9, 1.0, 2.0, 3.0, 0.5]
    assert_hint_hides(message, *expected, allowed=inputs + [0, 1])


def test_return_check_raises_not_implemented_for_the_stub():
    def stub(rewards, gamma):
        raise NotImplementedError()

    with pytest.raises(NotImplementedError):
        ch03.check_return_function(stub)


def test_library_calls_sees_through_wrappers_and_ignores_allowed_names():
    def wrapper(r, g):
        return l5.Trajectory(np.zeros(len(r) + 1, int), np.zeros(len(r), int), np.asarray(r)).discounted_return(g)

    result, calls = library_calls(wrapper, [1.0, 2.0], 0.5)
    assert result == 2.0 and "lecture5.returns.discounted_return" in calls
    _, calls = library_calls(good_return, [1.0, 2.0], 0.5)
    assert calls == []
    _, calls = library_calls(lambda: l5.hallway(3), modules=("lecture5.evaluation",))
    assert calls == []

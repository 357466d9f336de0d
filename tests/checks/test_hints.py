"""The hint oracle itself: it fails on a hint that shows a value in any spelling a student reads."""

from __future__ import annotations

import numpy as np
import pytest

from lecture5.checks import CheckFailed
from tests.checks.hints import assert_hint_hides, fails_with, failure, shown_numbers

VALUE = 0.45803

SHOWING = [
    f"Your G is off; it should be {VALUE!r}.",      # repr
    "close, but the answer is 0.5",                  # 1 decimal
    "aim for 0.46",                                  # 2 decimals
    "G = 0.458 here",                                # 3 decimals
    "G = 0.4580.",                                   # 4 decimals
    "about 45.8% of it",                             # percent
    "about 45.80 % of it",                           # percent with a space
    "about 46% of it",                               # percent, whole
    "G = 4.58e-01",                                  # scientific
    "G = 4.6E-1",                                    # scientific, capital E
    "expected −0.458",                               # the Unicode minus, sign aside
    "expected -0.458",
    "(0.4581)",                                      # within the check's tolerance
    "np.float64(0.45803)",
    "values [0.312 0.458 0.62]",
]


@pytest.mark.parametrize("hint", SHOWING)
def test_the_oracle_fails_on_every_spelling_of_the_value(hint):
    with pytest.raises(AssertionError, match="the hint shows"):
        assert_hint_hides(hint, VALUE)


@pytest.mark.parametrize("hint", [
    "Your sum starts its exponent at 1: the first reward is not discounted.",
    "use γ = 0.9 and a step cost of 0.1, over 3 steps",
    "0.47 is too far",                 # neither a rounding nor within tolerance
    "cell 458 raised",                 # a whole number is a count
    "0.0 and 1.00 say nothing; 100% neither",
    "ratio 4.59e-01",
])
def test_the_oracle_passes_a_hint_without_the_value(hint):
    assert_hint_hides(hint, VALUE)


def test_allowed_numbers_may_appear():
    with pytest.raises(AssertionError):
        assert_hint_hides("you typed 0.5, try again", VALUE)
    assert_hint_hides("you typed 0.5, try again", VALUE, allowed=[0.5])


def test_every_value_and_every_entry_of_an_array_is_looked_for():
    with pytest.raises(AssertionError, match="2.5"):
        assert_hint_hides("the weights are near 2.5", 7.0, np.array([1.2, 2.5, -0.3]))
    with pytest.raises(AssertionError, match="-0.3"):
        assert_hint_hides("bias -0.30", np.array([[1.2, 2.5], [-0.3, 8.0]]))
    assert_hint_hides("no numbers here", 7.0, np.array([1.2, 2.5, -0.3]), float("nan"))


def test_whole_values_are_found_as_whole_numbers():
    with pytest.raises(AssertionError):
        assert_hint_hides("the data set has 250 pairs", 250)
    assert_hint_hides("the data set has 251 pairs", 250, tol=0)


def test_the_numbers_of_a_hint_are_read_with_their_precision():
    assert shown_numbers("x = −0.25, 12.5 %, 3e-4") == [("−0.25", 0.25, 2, "plain"), ("12.5 %", 12.5, 1, "percent"),
                                                      ("3e-4", 3e-4, 0, "scientific")]


def _check(x):
    if x != 2:
        raise CheckFailed("count the steps again: 3 is not 0.458")


def test_failure_gives_the_message_and_fails_when_the_check_passes():
    assert failure(_check, 5) == "count the steps again: 3 is not 0.458"
    with pytest.raises(pytest.fail.Exception):
        failure(_check, 2)
    with pytest.raises(ZeroDivisionError):   # a check that breaks is no failure message
        failure(lambda x: 1 / 0, 5)


def test_fails_with_asks_for_the_hint_and_hides_the_secrets():
    assert fails_with(_check, 5, hint="steps again", secrets=[0.7]) == failure(_check, 5)
    with pytest.raises(AssertionError, match="count the steps"):
        fails_with(_check, 5, hint="the mean")
    with pytest.raises(AssertionError, match="0.458"):
        fails_with(_check, 5, hint="steps", secrets=[VALUE])
    fails_with(_check, 5, hint="steps", secrets=[VALUE], allowed=[0.458])

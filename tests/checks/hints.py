"""The one oracle for "a hint reveals no value": :func:`assert_hint_hides`.

A self-check's failure message may name the mistake, never the answer. A student
recognises an answer in many spellings, so every number written in the hint is read
(plain, with a thousands-free decimal point, a percentage, scientific notation, the
Unicode minus) and compared with each expected value at the precision the hint writes
it: ``0.5``, ``0.46``, ``0.458``, ``0.4580``, ``45.8%``, ``4.58e-01`` and
``0.45803`` all show 0.45803. A number also counts as shown when it lies within
``tol`` of the value (``0.4581`` passes a check of 0.458 to 3 decimals).

Numbers the hint may write although they agree with a value, because the exercise
gives them (a γ of 0.9, a step cost of 0.1) or because the student typed them, go in
``allowed``. The trivial spellings 0 and 1 (``0``, ``0.0``, ``1.00``, ``100%`` …) are always
allowed: they are everywhere in prose and say nothing.

:func:`failure` and :func:`fails_with` give a check's failure message to the test files of
every chapter.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from lecture5.checks import CheckFailed

__all__ = ["assert_hint_hides", "shown_numbers", "reveals", "failure", "fails_with"]

#: a number as a hint writes it: sign (ASCII or Unicode minus), digits, decimals, exponent, percent
_NUMBER = re.compile(r"(?<![\w.])([-+−]?)(\d+(?:\.\d+)?)(?:[eE]([-+−]?\d+))?(\s?%)?(?![\d])")
TRIVIAL = (0.0, 1.0)


def shown_numbers(hint: str) -> list[tuple[str, float, int, str]]:
    """``(token, |number|, decimals, kind)`` of every number in ``hint``; kind is
    ``plain``, ``percent`` or ``scientific`` (decimals of the mantissa)."""
    found = []
    for m in _NUMBER.finditer(hint):
        sign, digits, exponent, percent = m.groups()
        decimals = len(digits.split(".")[1]) if "." in digits else 0
        if exponent is not None:
            number, kind = float(f"{digits}e{exponent.replace('−', '-')}"), "scientific"
        elif percent:
            number, kind = float(digits), "percent"
        else:
            number, kind = float(digits), "plain"
        found.append((m.group(0).strip(), abs(number), decimals, kind))
    return found


def _agrees(number: float, decimals: int, kind: str, value: float, tol: float) -> bool:
    if kind == "percent":
        value, tol = 100 * value, 100 * tol
    if kind == "scientific":
        if value == 0:
            return number == 0
        return float(f"{value:.{decimals}e}") == number or abs(number - value) <= tol
    if kind == "plain" and decimals == 0 and value != round(value):
        return False  # a whole number is a count, not a rounded answer (``3 steps`` shows no 2.7)
    return round(value, decimals) == number or abs(number - value) <= tol


def reveals(hint: str, value, *, tol: float = 5e-4, allowed=()) -> list[str]:
    """The tokens of ``hint`` that show ``value`` (sign aside), minus those in ``allowed``."""
    value = abs(float(value))
    exempt = [abs(float(a)) for a in allowed]
    shown = []
    for token, number, decimals, kind in shown_numbers(hint):
        as_written = number / 100 if kind == "percent" else number
        if any(math.isclose(as_written, t, abs_tol=1e-12) for t in TRIVIAL):
            continue
        if any(math.isclose(number, a, abs_tol=1e-12) for a in exempt):
            continue
        if _agrees(number, decimals, kind, value, tol * max(1.0, value)):
            shown.append(token)
    return shown


def assert_hint_hides(hint: str, *values, tol: float = 5e-4, allowed=()) -> None:
    """Fail, naming the token and the value, if ``hint`` shows any of ``values``.

    ``values`` are numbers or arrays of numbers (each entry is a value);
    ``allowed`` numbers may appear in the hint whatever they agree with.
    """
    hint = str(hint)
    for value in values:
        for v in np.ravel(np.asarray(value, dtype=float)):
            if not math.isfinite(v):
                continue
            shown = reveals(hint, v, tol=tol, allowed=allowed)
            assert not shown, f"the hint shows {v!r} as {shown}: {hint!r}"


def failure(check, *args) -> str:
    """The message ``check(*args)`` fails with (:class:`~lecture5.checks.CheckFailed`); the test
    fails if the check passes."""
    with pytest.raises(CheckFailed) as info:
        check(*args)
    return str(info.value)


def fails_with(check, *args, hint, secrets=(), allowed=()) -> str:
    """:func:`failure` of ``check(*args)``, which must match the regular expression ``hint`` and
    show none of ``secrets`` (:func:`assert_hint_hides`, with ``allowed``)."""
    msg = failure(check, *args)
    assert re.search(hint, msg), msg
    assert_hint_hides(msg, *secrets, allowed=allowed)
    return msg

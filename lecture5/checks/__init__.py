"""Self-check feedback for the exercises: a pass, or a hint that names the likely mistake.

The checks never print the expected answer. Numbers a student computes by hand
are stored only as salted hashes of their rounded value (:func:`answer_hash`),
and so are the answers of multiple-choice questions; known wrong answers are
hashed too, each with the hint it deserves. Function exercises are checked by
comparing the student's function with the reference on test cases and
reporting *how* it differs (wrong sign, off by a factor of γ, wrong shape, ...),
never what it should have returned.

These checks are for students. The autograder does not trust them: hidden
tests in the grade cells re-check everything with plain Python.
One module per chapter (``lecture5.checks.ch03`` ...) holds that chapter's checks.
"""

from __future__ import annotations

import hashlib
import math
import numbers

__all__ = ["CheckFailed", "answer_hash", "require", "passed", "fail", "call_student",
           "check_number", "check_choice", "normalize_choice"]

_SALT = "lecture5:"


class CheckFailed(AssertionError):
    """Raised by a self-check with a hint; an ``AssertionError`` so nbgrader counts it as a fail."""

    def _render_traceback_(self):
        # IPython shows just the hint, not the checker's own source lines.
        return [f"\x1b[31mCheckFailed\x1b[0m: {self}"]


def _render_number(value, decimals: int) -> str:
    x = round(float(value), decimals)
    if x == 0:
        x = 0.0  # -0.0 and 0.0 hash alike
    return f"{x:.{decimals}f}"


def answer_hash(value, decimals: int | None = 3) -> str:
    """Salted SHA-256 of an answer: a number rounded to ``decimals``, or a normalized choice.

    Examples
    --------
    >>> answer_hash(0.4580001) == answer_hash(0.458)
    True
    >>> answer_hash("B") == answer_hash(" b ")
    True
    """
    if isinstance(value, str):
        text = normalize_choice(value)
    else:
        text = _render_number(value, decimals)
    return hashlib.sha256((_SALT + text).encode()).hexdigest()[:16]


def normalize_choice(value) -> str:
    """A multiple-choice answer as a lower-case letter without spaces or brackets."""
    return str(value).strip().strip("()").strip().lower()


def require(value, what: str):
    """Raise ``NotImplementedError`` if the student has not answered yet (``None`` or ``...``)."""
    if value is None or value is Ellipsis:
        raise NotImplementedError(f"{what} is not answered yet: replace None with your answer and rerun.")
    return value


def call_student(label, func, *args, what="your function", **kwargs):
    """Call the student's function; turn a crash (other than the stub's) into a hint.

    ``NotImplementedError`` (a blank answer) and :class:`CheckFailed` pass through.
    """
    try:
        return func(*args, **kwargs)
    except (NotImplementedError, CheckFailed):
        raise
    except Exception as exc:  # noqa: BLE001 - any crash becomes feedback
        fail(label, f"{what} raised {type(exc).__name__}: {exc}")


def passed(label: str, detail: str = "") -> None:
    """Print the pass message of a self-check."""
    print(f"✔ {label}: passed." + (f" {detail}" if detail else ""))


def fail(label: str, hint: str):
    """Raise :class:`CheckFailed` with a hint (never with the answer)."""
    raise CheckFailed(f"{label}: not yet. {hint}")


def _as_number(value, label):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        try:
            import numpy as np

            if isinstance(value, np.ndarray) and value.size == 1:
                value = value.item()
        except ImportError:  # pragma: no cover
            pass
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        fail(label, f"expected a single number, got {type(value).__name__} {value!r}.")
    if not math.isfinite(float(value)):
        fail(label, f"expected a finite number, got {value!r}.")
    return float(value)


def check_number(value, *, label: str, answer: str, decimals: int = 3,
                 hints: dict[str, str] | None = None,
                 otherwise: str = "Recompute it step by step; the check compares your number to 3 decimals.",
                 explanation: str = "") -> None:
    """Check a number typed by hand against the hash ``answer`` of the correct value.

    Parameters
    ----------
    value : the student's number (``None`` means not answered yet)
    label : name of the exercise, shown in the feedback
    answer : :func:`answer_hash` of the correct value at ``decimals``
    hints : maps the hash of a known wrong value to the hint for that mistake
    otherwise : the hint for any other wrong value
    explanation : printed after a pass

    Examples
    --------
    >>> check_number(0.5, label="demo", answer=answer_hash(0.5))
    ✔ demo: passed.
    >>> check_number(0.25, label="demo", answer=answer_hash(0.5),
    ...              hints={answer_hash(0.25): "you halved it twice."})
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: demo: not yet. you halved it twice.
    """
    require(value, label)
    x = _as_number(value, label)
    h = answer_hash(x, decimals)
    if h == answer:
        passed(label, explanation)
        return
    hints = hints or {}
    fail(label, hints.get(h, otherwise))


def check_choice(choice, *, label: str, answer: str, choices: str = "abcd",
                 hints: dict[str, str] | None = None, explanation: str = "") -> None:
    """Check a multiple-choice answer; explain after a right answer, hint after a wrong one.

    ``answer`` is :func:`answer_hash` of the right letter; ``hints`` maps each
    wrong letter to why it is wrong (without naming the right one).

    Examples
    --------
    >>> check_choice("b", label="quiz", answer=answer_hash("b"), explanation="Because.")
    ✔ quiz: passed. Because.
    >>> check_choice("e", label="quiz", answer=answer_hash("b"))
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: quiz: not yet. Answer with one letter out of a, b, c, d; got 'e'.
    """
    require(choice, label)
    letter = normalize_choice(choice)
    if len(letter) != 1 or letter not in choices:
        fail(label, f"Answer with one letter out of {', '.join(choices)}; got {choice!r}.")
    if answer_hash(letter) == answer:
        passed(label, explanation)
        return
    hints = hints or {}
    fail(label, hints.get(letter, "That choice does not fit; reread the section and try another."))

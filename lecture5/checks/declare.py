"""The declarative checks every chapter uses: a function exercise described as data, a computed value,
a hand answer stored as a hash, a multiple-choice question, a prediction.

Built on :mod:`lecture5.checks.core` (the primitives that raise hints and call student code);
re-exported by :mod:`lecture5.checks`.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .. import personal
from .core import answer_hash, as_number, call_student, close, fail, normalize_choice, passed, require

__all__ = ["Case", "Mistake", "Library", "first_hint", "check_function", "check_value", "check_number",
           "check_choice", "check_prediction", "check_personal"]


# --------------------------------------------------------------------------- declarative checks

@dataclass(frozen=True)
class Mistake:
    """A known mistake and its hint (a string, or ``hint(got, *args)``, e.g. to name the output's shape).

    ``compute(*args)`` returns what the mistaken solution gives on a case (``None``: the
    mistake does not apply there); or ``test(got, *args)`` is true when the output shows it.
    For a value exercise, ``args`` is empty.
    """

    hint: str | Callable
    compute: Callable | None = None
    test: Callable | None = None

    def matches(self, got, args=(), compare=close) -> bool:
        if self.test is not None:
            return bool(self.test(got, *args))
        wrong = self.compute(*args)
        return wrong is not None and compare(got, wrong)


def first_hint(got, mistakes: Sequence[Mistake], args=(), compare=close) -> str | None:
    """The hint of the first mistake that ``got`` shows, or None."""
    for m in mistakes:
        if m.matches(got, args, compare):
            return m.hint(got, *args) if callable(m.hint) else m.hint
    return None


@dataclass(frozen=True)
class Case:
    """One call of the student's function: ``name`` is how hints name it ("f([1.0], 0.5)").

    ``prefix`` starts a hint about this case (default ``"on NAME: "``); ``otherwise`` replaces the
    exercise's fallback hint here; ``judge(got)`` replaces the comparison with the reference
    (returns a hint, or None when ``got`` is right); ``convert`` replaces the exercise's validator."""

    name: str
    args: tuple = ()
    prefix: str | None = None
    otherwise: str | None = None
    judge: Callable | None = None
    convert: Callable | None = None

    def say(self, hint: str) -> str:
        return (f"on {self.name}: " if self.prefix is None else self.prefix) + hint


@dataclass(frozen=True)
class Library:
    """What library code a function answer must not call: ``modules`` (``allowed`` names excepted).

    With ``case`` None every call of the student's function runs under the spy; otherwise one extra
    call, ``case``, does, after every case has passed. ``advice`` ends the hint."""

    modules: tuple = ("lecture5",)
    allowed: tuple = ()
    advice: str = "write the computation yourself."
    case: Case | None = None


def _changed(before, after) -> bool:
    if isinstance(before, np.ndarray):
        return not np.array_equal(before, after)
    if isinstance(before, (list, tuple)):
        return len(before) != len(after) or any(_changed(b, a) for b, a in zip(before, after))
    return False


def _judge(case, got, reference, mistakes, compare, otherwise):
    """The hint for ``got`` on ``case``, or None if it is right."""
    if case.judge is not None:
        hint = case.judge(got)
        return None if hint is None else case.say(hint)
    want = reference(*case.args)
    if compare(got, want):
        return None
    hint = first_hint(got, mistakes, case.args, compare) or case.otherwise
    if hint is None:
        hint = otherwise(got, want, *case.args) if callable(otherwise) else otherwise
    return case.say(hint)


def check_function(label: str, func, *, name: str, cases: Sequence[Case], reference: Callable | None = None,
                   mistakes: Sequence[Mistake] = (), convert: Callable | None = None, compare=close,
                   otherwise: str | Callable = "your result differs from the reference on this case.",
                   library: Library | None = Library(), keep_inputs: str | None = None,
                   success: str | None = "") -> None:
    """Check a function answer: run it on ``cases``, compare with ``reference``, name the mistake.

    For each case in turn: call ``func`` on a copy of ``case.args`` (a crash becomes a hint),
    validate the output with ``convert(label, out, case.name)`` (or the case's own), fail with ``keep_inputs`` if the
    call changed its arguments, then compare with ``reference(*case.args)``. At the first wrong
    case the hint is that of the first matching :class:`Mistake`, else ``case.otherwise``, else
    ``otherwise`` (a string, or ``otherwise(got, want, *case.args)``). Then the :class:`Library` spy, and the
    pass message with ``success`` (``None``: no message, the caller checks more and reports).

    Examples
    --------
    >>> square = [Case("square(3)", (3,)), Case("square(-2)", (-2,))]
    >>> check_function("demo", lambda x: x * x, name="square", cases=square,
    ...                reference=lambda x: x ** 2, convert=as_number, library=None)
    ✔ demo: passed.
    >>> check_function("demo", lambda x: 2 * x, name="square", cases=square, reference=lambda x: x ** 2,
    ...                mistakes=[Mistake("you doubled x.", compute=lambda x: 2 * x)], library=None)
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: demo: not yet. on square(3): you doubled x.
    """
    require(func, label)
    if not callable(func):
        fail(label, f"{name} must be a function, got {type(func).__name__}.")
    spy = {} if library is None or library.case is not None else {
        "modules": library.modules, "allowed": library.allowed, "advice": library.advice}
    for case in cases:
        given = copy.deepcopy(case.args)
        got = call_student(label, func, *given, what=case.name, **spy)
        if (case.convert or convert) is not None:
            got = (case.convert or convert)(label, got, case.name)
        if keep_inputs and _changed(case.args, given):
            fail(label, case.say(keep_inputs))
        hint = _judge(case, got, reference, mistakes, compare, otherwise)
        if hint is not None:
            fail(label, hint)
    if library is not None and library.case is not None:
        call_student(label, func, *copy.deepcopy(library.case.args), what=library.case.name,
                     modules=library.modules, allowed=library.allowed, advice=library.advice)
    if success is not None:
        passed(label, success)


def _detail(detail, got, want):
    return detail(got, want) if callable(detail) else detail


def check_value(label: str, value, *, answers: Sequence[tuple[Callable, Any]], mistakes: Sequence[Mistake] = (),
                rules: Sequence[Mistake] = (), convert: Callable | None = None, compare=close,
                otherwise: str = "your answer differs from the reference.") -> None:
    """Check a value the student computed against values the library computes, never shown.

    ``convert(label, value)`` validates it; ``rules`` are tested first (``Mistake(hint,
    test=...)``: whatever the answer, these fail it); then ``answers`` lists ``(compute,
    detail)`` pairs: the value passes if it matches one ``compute()`` (``None``: skip), and the
    pass message says ``detail`` (or ``detail(got, want)``). Else the first matching mistake's
    hint, or ``otherwise``.

    Examples
    --------
    >>> check_value("demo", 0.5, answers=[(lambda: 0.5, "Right.")], convert=as_number)
    ✔ demo: passed. Right.
    >>> check_value("demo", 50.0, answers=[(lambda: 0.5, "")], convert=as_number,
    ...             mistakes=[Mistake("a percentage?", compute=lambda: 50.0)])
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: demo: not yet. a percentage?
    """
    require(value, label)
    got = value if convert is None else convert(label, value)
    hint = first_hint(got, rules)
    if hint is not None:
        fail(label, hint)
    for compute, detail in answers:
        want = compute()
        if want is not None and compare(got, want):
            passed(label, _detail(detail, got, want))
            return
    fail(label, first_hint(got, mistakes, (), compare) or otherwise)


def check_number(value, *, label: str, answer: str | Sequence[str], decimals: int = 3,
                 hints: dict[str, str] | None = None, rules: Sequence[Mistake] = (),
                 otherwise: str | Callable = "Recompute it step by step; the check compares your number to "
                                             "3 decimals.",
                 explanation: str = "") -> None:
    """Check a number typed by hand against the hash ``answer`` of the correct value.

    Parameters
    ----------
    value : the student's number (``None`` means not answered yet)
    label : name of the exercise, shown in the feedback
    answer : :func:`answer_hash` of the correct value at ``decimals``, salted with ``label``
        (or a collection of them)
    hints : maps the hash (same salt) of a known wrong value to the hint for that mistake
    rules : mistakes tested first (``Mistake(hint, test=lambda x: ...)``)
    otherwise : the hint for any other wrong value (or ``otherwise(x)``)
    explanation : printed after a pass

    Examples
    --------
    >>> check_number(0.5, label="demo", answer=answer_hash(0.5, salt="demo"))
    ✔ demo: passed.
    >>> check_number(0.25, label="demo", answer=answer_hash(0.5, salt="demo"),
    ...              hints={answer_hash(0.25, salt="demo"): "you halved it twice."})
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: demo: not yet. you halved it twice.
    """
    require(value, label)
    x = as_number(label, value)
    hint = first_hint(x, rules)
    if hint is not None:
        fail(label, hint)
    h = answer_hash(x, decimals, salt=label)
    if h == answer or (not isinstance(answer, str) and h in answer):
        passed(label, explanation)
        return
    hints = hints or {}
    fail(label, hints[h] if h in hints else otherwise(x) if callable(otherwise) else otherwise)


def check_prediction(choice, *, label: str, answer: str, feedback: Mapping[str, str]) -> None:
    """Check a prediction, graded for commitment: any valid option passes, a blank or an invalid one does not.

    After the pass it says whether the prediction will match the measurement that follows,
    and why (the feedback of the chosen option, as for :func:`check_choice`), so committing
    first and reading second is what pays.

    Examples
    --------
    >>> fb = {"a": "No: it halves.", "b": "Yes: it doubles."}
    >>> check_prediction("a", label="Prediction 1", answer=answer_hash("b", salt="Prediction 1"), feedback=fb)
    ✔ Prediction 1: passed. You committed to (a): that earns the point. The measurement below will disagree: No: it halves.
    >>> check_prediction("z", label="Prediction 1", answer=answer_hash("b", salt="Prediction 1"), feedback=fb)
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: Prediction 1: not yet. Answer with one letter out of a, b; got 'z'.
    """
    require(choice, label)
    letters = sorted(feedback)
    letter = normalize_choice(choice)
    if len(letter) != 1 or letter not in letters:
        fail(label, f"Answer with one letter out of {', '.join(letters)}; got {choice!r}.")
    verdict = ("The measurement below will agree: " if answer_hash(letter, salt=label) == answer
               else "The measurement below will disagree: ")
    passed(label, f"You committed to ({letter}): that earns the point. {verdict}{feedback[letter]}")


def check_choice(choice, *, label: str, answer: str, feedback: Mapping[str, str]) -> None:
    """Check a multiple-choice answer: every option has its own feedback, right or wrong.

    ``feedback`` maps *every* option letter to its text: for a wrong letter, why it does
    not fit (without naming the right one); for the right letter, the explanation printed
    after the pass. So the data shows no gap where the answer is. ``answer`` is the
    :func:`answer_hash` of the right letter, salted with ``label``.

    Examples
    --------
    >>> fb = {"a": "No.", "b": "Because.", "c": "Nope.", "d": "Not that."}
    >>> check_choice("b", label="quiz", answer=answer_hash("b", salt="quiz"), feedback=fb)
    ✔ quiz: passed. Because.
    >>> check_choice("a", label="quiz", answer=answer_hash("b", salt="quiz"), feedback=fb)
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: quiz: not yet. No.
    >>> check_choice("e", label="quiz", answer=answer_hash("b", salt="quiz"), feedback=fb)
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: quiz: not yet. Answer with one letter out of a, b, c, d; got 'e'.
    """
    require(choice, label)
    letters = sorted(feedback)
    letter = normalize_choice(choice)
    if len(letter) != 1 or letter not in letters:
        fail(label, f"Answer with one letter out of {', '.join(letters)}; got {choice!r}.")
    if answer_hash(letter, salt=label) == answer:
        passed(label, feedback[letter])
        return
    fail(label, feedback[letter])


def check_personal(value, *, label: str, item: str, answer: Callable, mistakes: Sequence[tuple[str, Callable]] = (),
                   decimals: int = 3, explanation: str = "",
                   otherwise: str = "Recompute it from your numbers step by step; the check compares to 3 "
                                    "decimals.") -> None:
    """Check a number worked out by hand from the student's own parameters (:mod:`lecture5.personal`).

    ``answer(n)`` computes the right value from the running student's :class:`~lecture5.personal.Numbers`
    ``n`` (never shown); ``mistakes`` are ``(hint, compute(n))`` pairs of the usual slips, tried in
    order. The value passes within half a unit of its ``decimals``-th decimal. Without a login it
    fails with :data:`lecture5.personal.HOW_TO_LOGIN`, never a traceback.

    Examples
    --------
    >>> import os
    >>> saved = os.environ.get("LECTURE5_STUDENT")
    >>> os.environ["LECTURE5_STUDENT"] = "alice"
    >>> n = personal.numbers("chain")
    >>> V = n.r_A + n.gamma * n.r_B + n.gamma ** 2 * n.r_C
    >>> check_personal(round(V, 3), label="demo", item="chain",
    ...                answer=lambda n: n.r_A + n.gamma * n.r_B + n.gamma ** 2 * n.r_C)
    ✔ demo: passed. Right for your numbers (alice).
    >>> check_personal(n.r_A + n.r_B + n.r_C, label="demo", item="chain",
    ...                answer=lambda n: n.r_A + n.gamma * n.r_B + n.gamma ** 2 * n.r_C,
    ...                mistakes=[("no discount?", lambda n: n.r_A + n.r_B + n.r_C)])
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: demo: not yet. no discount?
    >>> if saved is None:   # the process's own login back (a test run's other tests need it)
    ...     del os.environ["LECTURE5_STUDENT"]
    ... else:
    ...     os.environ["LECTURE5_STUDENT"] = saved
    """
    require(value, label)
    x = as_number(label, value)
    try:
        mine = personal.mine(item)
    except personal.NoLogin:
        fail(label, personal.HOW_TO_LOGIN)
    tol = 0.5 * 10.0 ** -decimals + 1e-9
    want = float(answer(mine))
    if abs(x - want) <= tol:
        passed(label, f"Right for your numbers ({mine.login}). {explanation}".strip())
        return
    for hint, compute in mistakes:
        wrong = compute(mine)
        if wrong is not None and abs(float(wrong) - want) > tol and abs(x - float(wrong)) <= tol:
            fail(label, hint)
    fail(label, otherwise)

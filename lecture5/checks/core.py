"""What every self-check is made of: the hint-raising primitives, validators, and the
declarative description of a function exercise's check.

Re-exported by :mod:`lecture5.checks`; the chapter modules use nothing else. A chapter's
check is mostly data:

* :class:`Case` -- one call of the student's function (its arguments and how the hint names it);
* :class:`Mistake` -- a known wrong answer and its hint, given as what the mistaken solution
  returns (``compute``) or as a test on the student's output (``test``);
* :class:`Library` -- which library code the answer must not call, and what to say if it does;

and one call of :func:`check_function` (a function answer), :func:`check_value` (a computed
value), :func:`check_number` (a hand answer, stored as a hash) or :func:`check_choice` (a quiz).
Student functions are only ever *called*: under the grader, where grade cells run in the
grader's own process, they arrive as proxies whose calls run in the student's kernel
(:mod:`lecture5.grading.judge`), and the same checks work on them.
"""

from __future__ import annotations

import copy
import hashlib
import math
import numbers
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .._spy import exempt, library_calls

__all__ = ["CheckFailed", "answer_hash", "normalize_choice", "require", "passed", "fail",
           "call_student", "as_number", "as_array", "as_vector", "close",
           "check_number", "check_choice", "Case", "Mistake", "Library", "first_hint",
           "check_function", "check_value", "with_course_function", "call_student_many", "check_prediction"]

_SALT = "lecture5:"


class CheckFailed(AssertionError):
    """Raised by a self-check with a hint; an ``AssertionError`` so nbgrader counts it as a fail."""

    def _render_traceback_(self):
        # IPython shows just the hint, not the checker's own source lines.
        return [f"\x1b[31mCheckFailed\x1b[0m: {self}"]


CheckFailed.__module__ = "lecture5.checks"   # its public home


# --------------------------------------------------------------------------- primitives

def _render_number(value, decimals: int) -> str:
    x = round(float(value), decimals)
    if x == 0:
        x = 0.0  # -0.0 and 0.0 hash alike
    return f"{x:.{decimals}f}"


def answer_hash(value, decimals: int | None = 3, *, salt: str) -> str:
    """SHA-256 of an answer, salted with its exercise: a number rounded to ``decimals``, or a choice.

    ``salt`` is the exercise's own id (its check's ``label``), so the same answer hashes
    differently in every exercise: a hash says nothing about any other exercise.

    Examples
    --------
    >>> answer_hash(0.4580001, salt="Exercise 3.1") == answer_hash(0.458, salt="Exercise 3.1")
    True
    >>> answer_hash("B", salt="quiz") == answer_hash(" b ", salt="quiz")
    True
    >>> answer_hash("b", salt="quiz") == answer_hash("b", salt="another quiz")
    False
    """
    if isinstance(value, str):
        text = normalize_choice(value)
    else:
        text = _render_number(value, decimals)
    return hashlib.sha256(f"{_SALT}{salt}:{text}".encode()).hexdigest()[:16]


def normalize_choice(value) -> str:
    """A multiple-choice answer as a lower-case letter without spaces or brackets."""
    return str(value).strip().strip("()").strip().lower()


def require(value, what: str):
    """Raise ``NotImplementedError`` if the student has not answered yet (``None`` or ``...``)."""
    if value is None or value is Ellipsis:
        raise NotImplementedError(f"{what} is not answered yet: replace None with your answer and rerun.")
    return value


def passed(label: str, detail: str = "") -> None:
    """Print the pass message of a self-check."""
    print(f"✔ {label}: passed." + (f" {detail}" if detail else ""))


def fail(label: str, hint: str):
    """Raise :class:`CheckFailed` with a hint (never with the answer)."""
    raise CheckFailed(f"{label}: not yet. {hint}")


def _call(label, func, args, kwargs, what):
    try:
        return func(*args, **kwargs)
    except (NotImplementedError, CheckFailed):
        raise
    except Exception as exc:  # noqa: BLE001 - any crash becomes feedback
        fail(label, f"{what} raised {type(exc).__name__}: {exc}")


def _library_hint(what, names, modules, advice):
    shown = [n for n in names if not any(part[:1] in "_<" for part in n.split("."))] or list(names)
    where = ", ".join(shown[:3])
    where = f"lecture5's own code ({where})" if tuple(modules) == ("lecture5",) else where
    return (f"{what} calls {where}: {advice} The graded tests give no points to a function that "
            "calls the library.")


def call_student(label, func, *args, what="your function", modules=None, allowed=(),
                 advice="write the computation yourself.", **kwargs):
    """Call the student's function; turn a crash (other than the stub's) into a hint.

    ``NotImplementedError`` (a blank answer) and :class:`CheckFailed` pass through. With
    ``modules`` (e.g. ``("lecture5",)``) the call runs under the library spy
    (:func:`lecture5._spy.library_calls`, with ``allowed`` names whitelisted), and
    entering those modules fails with a hint that ends in ``advice``.

    Examples
    --------
    >>> call_student("demo", abs, -2.0)
    2.0
    >>> call_student("demo", lambda: 1 / 0, what="f()")
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: demo: not yet. f() raised ZeroDivisionError: division by zero
    >>> import lecture5
    >>> call_student("demo", lecture5.discounted_return, [1.0], 0.5, modules=("lecture5",))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: demo: not yet. your function calls lecture5's own code (...
    """
    if modules is None:
        return _call(label, func, args, kwargs, what)
    if getattr(func, "__l5_spied__", None) is not None:   # a proxy of the kernel: the kernel watches
        result, names = _call(label, lambda *a, **k: library_calls(func, *a, modules=modules, allowed=allowed,
                                                                     **k), args, kwargs, what)
    else:
        result, names = library_calls(_call, label, func, args, kwargs, what, modules=modules, allowed=allowed)
    if names:
        fail(label, _library_hint(what, names, modules, advice))
    return result


def call_student_many(label, func, arglist, *, what="your function"):
    """``[func(*args) for args in arglist]``, a crash (other than the stub's) turned into a hint.

    A proxy of the kernel (under the grader) gets all the calls in one round trip; a
    generator shared by the calls is shared in the kernel too.
    """
    batch = getattr(func, "calls", None) if type(func).__name__ == "KernelFunction" else None
    if batch is None:
        return [_call(label, func, tuple(args), {}, what) for args in arglist]
    results = _call(label, lambda: batch([tuple(a) for a in arglist], errors="keep"), (), {}, what)
    for result in results:
        if isinstance(result, NotImplementedError):
            raise result
        if isinstance(result, Exception):
            fail(label, f"{what} raised {type(result).__name__}: {result}")
    return results


def with_course_function(func, name: str, replacement):
    """``func`` as it runs when ``name`` in its globals is the course function ``replacement``.

    So one exercise can be judged on its own when it calls another one (Exercise 5.3
    sweeps with a correct ``bellman_backup``). While the replacement runs the library spy
    does not count it. A proxy of the kernel (under the grader) substitutes in the kernel.
    """
    remote = getattr(func, "__l5_substitute__", None)
    if remote is not None:
        return remote({name: replacement})
    scope = getattr(func, "__globals__", None)
    if scope is None or name not in scope:
        return func

    def substituted(*args, **kwargs):
        saved = scope[name]
        scope[name] = replacement
        try:
            with exempt(replacement):
                return func(*args, **kwargs)
        finally:
            scope[name] = saved

    return substituted


# --------------------------------------------------------------------------- validators

def _subject(what, value):
    """How a hint names a value: what a call returned, or the answer itself."""
    return f"{what} returned {type(value).__name__}" if what else f"got {type(value).__name__}"


def _returned_none(label, value, what):
    if value is None and what:
        fail(label, f"{what} returned None: did you forget the `return` statement?")


def as_number(label, value, what=None, meaning=""):
    """``value`` as a finite float, or a hint. ``what`` names the call that returned it (None: the
    student's own answer); ``meaning`` says what the one number stands for.

    Examples
    --------
    >>> as_number("demo", 2)
    2.0
    >>> as_number("demo", [1.0, 2.0], what="f()", meaning="their sum")
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: demo: not yet. f() returned a list; return one number, their sum.
    """
    _returned_none(label, value, what)
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.item()
    if what and isinstance(value, (list, tuple, np.ndarray)):
        fail(label, f"{what} returned a {type(value).__name__}; return one number"
                    f"{', ' + meaning if meaning else ''}.")
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        fail(label, f"expected a single number, {_subject(what, value)}.")
    if not math.isfinite(float(value)):
        fail(label, "expected a finite number" + (f", but {what} returned {value!r}." if what else "."))
    return float(value)


def as_array(label, value, what=None):
    """``value`` as a float array without NaN or inf, or a hint."""
    _returned_none(label, value, what)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        fail(label, f"expected a numpy array of numbers, {_subject(what, value)}.")
    if not np.all(np.isfinite(arr)):
        fail(label, f"{what or 'your array'} {'returned' if what else 'holds'} NaN or inf values.")
    return arr


def as_vector(label, value, n, what=None):
    """``value`` as a flat float array of ``n`` finite values, or a hint.

    Examples
    --------
    >>> as_vector("demo", [1, 2], 3, what="f()")
    Traceback (most recent call last):
    ...
    lecture5.checks.CheckFailed: demo: not yet. f() returned shape (2,); return one value per state, shape (3,).
    """
    arr = as_array(label, value, what)
    if arr.shape != (n,):
        fail(label, f"{what or 'your array'} {'returned' if what else 'has'} shape {arr.shape}; return one "
                    f"value per state, shape ({n},).")
    return arr


def close(got, want, tol: float = 1e-9) -> bool:
    """Whether ``got`` equals ``want`` (numbers or arrays of one shape) within ``tol`` · max(1, |want|).

    Examples
    --------
    >>> close(1.0 + 1e-12, 1.0), close([1.0, 2.0], [1.0]), close(np.ones(2), [1.0, 1.0])
    (True, False, True)
    """
    a, b = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= tol * np.maximum(1.0, np.abs(b))))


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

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

import hashlib
import math
import numbers

import numpy as np

from .._spy import exempt, library_calls

__all__ = ["CheckFailed", "answer_hash", "normalize_choice", "require", "passed", "fail",
           "call_student", "call_student_many", "with_course_function", "as_number", "as_array", "as_vector", "close"]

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
    batch = func.calls if getattr(type(func), "l5_batches_calls", False) else None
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

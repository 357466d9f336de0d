"""What hidden tests and self-checks share: the one library-call spy, and plain comparisons.

Hidden tests (the lines between ``### BEGIN HIDDEN TESTS`` and ``### END HIDDEN TESTS``
in the masters) import this module as ``from lecture5.grading import hidden as _h``.
Under the grader they run in a namespace the grader builds (see
:mod:`lecture5.grading.guard`): pristine builtins, freshly restored ``lecture5`` and numpy
modules, and the student's own names wrapped so that student code runs on a thread of
its own. Outside the grader (nbval on the masters, a student's own kernel) the same
helpers work directly.

The module needs nothing beyond the standard library: it is imported in students'
kernels too (by the self-checks), where nbgrader is not installed.
"""

from __future__ import annotations

import os
import sys

__all__ = ["library_calls", "no_library", "number", "floats", "close", "choice"]

_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + os.sep
_NOT_COUNTED = (os.path.join(_PACKAGE, "checks") + os.sep, os.path.join(_PACKAGE, "grading") + os.sep)


def counts(frame, modules, allowed) -> str | None:
    """``"module.function"`` if entering ``frame`` is a call into the library that counts, else None.

    A function counts if its module is one of ``modules`` or inside one of them; with
    ``"lecture5"`` among them, any code from lecture5's own files counts too, even when
    re-bound under another module's name. The self-checks (``lecture5.checks``), the grader
    (``lecture5.grading``) and functions named in ``allowed`` never count.
    """
    name = frame.f_code.co_name
    if name in allowed:
        return None
    mod = frame.f_globals.get("__name__", "") or ""
    if not isinstance(mod, str):
        mod = ""
    path = frame.f_code.co_filename
    if mod.startswith(("lecture5.checks", "lecture5.grading")) or path.startswith(_NOT_COUNTED):
        return None
    if any(mod == m or mod.startswith(m + ".") for m in modules) or (
            "lecture5" in modules and path.startswith(_PACKAGE)):
        return f"{mod}.{name}"
    return None


def _guard():
    guard = sys.modules.get("lecture5.grading.guard")
    return guard if guard is not None and guard.active() else None


def library_calls(func, *args, modules=("lecture5",), allowed=(), **kwargs):
    """Run ``func(*args, **kwargs)``; return ``(result, names)`` of the library functions it entered.

    Names come back as ``"module.function"``, sorted, without repeats; see :func:`counts`
    for what counts. Exceptions from ``func`` propagate. Under the grader, student code
    runs on threads of its own, and the spy goes with it there.

    Examples
    --------
    >>> import lecture5
    >>> result, names = library_calls(lambda: lecture5.discounted_return([1.0, 1.0], 0.5))
    >>> result, 'lecture5.returns.discounted_return' in names
    (1.5, True)
    >>> library_calls(lambda: sum([1.0, 0.5]))
    (1.5, [])
    """
    modules, allowed = tuple(modules), tuple(allowed)
    guard = _guard()
    if guard is not None:
        with guard.tracing(modules, allowed) as seen:
            result = func(*args, **kwargs)
        return result, sorted(set(seen))
    seen = []

    def spy(frame, event, arg):
        if event == "call":
            hit = counts(frame, modules, allowed)
            if hit:
                seen.append(hit)

    previous = sys.getprofile()
    sys.setprofile(spy)
    try:
        result = func(*args, **kwargs)
    finally:
        sys.setprofile(previous)
    return result, sorted(set(seen))


def no_library(func, *args, what: str = "the function", modules=("lecture5",), allowed=(), **kwargs):
    """Call ``func(*args, **kwargs)`` and fail if it enters the library; return its result.

    Examples
    --------
    >>> no_library(abs, -2.0, what="abs")
    2.0
    """
    result, names = library_calls(func, *args, modules=modules, allowed=allowed, **kwargs)
    if names:
        raise AssertionError(f"{what} uses lecture5's own implementation")
    return result


def number(value, what: str = "the answer") -> float:
    """``value`` as a plain float; fail on ``None``, booleans, strings, containers and NaN.

    Examples
    --------
    >>> number(3)
    3.0
    """
    if value is None or isinstance(value, (bool, str, bytes, list, tuple, dict, set)):
        raise AssertionError(f"{what} must be one number, not {type(value).__name__}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise AssertionError(f"{what} must be one number, not {type(value).__name__}") from None
    if x != x or x in (float("inf"), float("-inf")):
        raise AssertionError(f"{what} must be a finite number")
    return x


def floats(values, n: int | None = None, what: str = "the result") -> list[float]:
    """``values`` (a sequence or a 1-d array) as a list of floats, of length ``n`` if given.

    Examples
    --------
    >>> floats((1, 2.5), n=2)
    [1.0, 2.5]
    """
    if values is None or isinstance(values, (str, bytes, dict)):
        raise AssertionError(f"{what} must be a sequence of numbers, not {type(values).__name__}")
    if hasattr(values, "tolist"):
        values = values.tolist()
    try:
        out = [number(v, what) for v in values]
    except TypeError:
        raise AssertionError(f"{what} must be a sequence of numbers, not {type(values).__name__}") from None
    if n is not None and len(out) != n:
        raise AssertionError(f"{what} must have {n} values, not {len(out)}")
    return out


def close(got, want, tol: float = 1e-6) -> bool:
    """Whether ``got`` equals ``want`` within ``tol``: two numbers, or two sequences of numbers.

    Examples
    --------
    >>> close(0.4580001, 0.458), close([1.0, 2.0], [1.0, 2.1]), close([1.0], [1.0, 2.0])
    (True, False, False)
    """
    if isinstance(want, (int, float)):
        return -tol <= number(got) - want <= tol
    got, want = floats(got), floats(want)
    return len(got) == len(want) and all(-tol <= a - b <= tol for a, b in zip(got, want))


def choice(value) -> str:
    """A multiple-choice answer as one lower-case letter (``" (B) "`` → ``"b"``); ``""`` if not a string.

    Examples
    --------
    >>> choice(" (B) "), choice(2)
    ('b', '')
    """
    if type(value) is not str:
        return ""
    return value.strip().strip("()").strip().lower()

"""What hidden tests share: plain comparisons, the no-course-answer rule, batched calls, a memory.

Hidden tests (the lines between ``### BEGIN HIDDEN TESTS`` and ``### END HIDDEN TESTS``
in the masters) import this module as ``from lecture5.grading import hidden as _h``.
Under the grader they run in the grading process (:mod:`lecture5.grading.judge`): the
student's values arrive as plain data and the student's functions as proxies whose calls
run in the kernel. On the masters (nbval, a TA's own kernel) the same code runs directly
on the notebook's names. Both ways the helpers mean the same:

* :func:`no_library` calls a student function and fails if it used the course's own
  implementation of what it was asked to write: by what the grader read in the answer
  cells before anything ran (:func:`begin_notebook`), or by the course functions the call
  entered (under the grader, as the kernel reports them: a missing report fails too);
* :func:`calls` sends many calls of one function in one round trip;
* :func:`remember` / :func:`recall` carry a result from one grade cell to a later one of the
  same notebook, so that a test never calls a student function again after later answer
  cells ran (they could have changed it) and believes it.

The module needs only the standard library (and :mod:`lecture5._spy`).
"""

from __future__ import annotations

from .._spy import library_calls

__all__ = ["begin_notebook", "remember", "recall", "own_work", "calls", "no_library", "no_library_calls",
           "library_calls", "split_call", "number", "floats", "close", "choice"]

_STATE: dict = {"own_answers": {}, "memory": {}}


def begin_notebook(own_answers: dict | None = None) -> None:
    """A new notebook: forget what earlier grade cells remembered.

    ``own_answers`` maps a lab's function name (the ``what`` of :func:`no_library`) to why
    its answer earns nothing: the grader's reading of the answer cells
    (:func:`lecture5.grading.scan.course_answer_uses`).
    """
    _STATE["own_answers"] = dict(own_answers or {})
    _STATE["memory"] = {}


def remember(key: str, value) -> None:
    """Keep ``value`` (plain data the test computed or fetched) for a later grade cell."""
    _STATE["memory"][key] = value


_NOTHING = object()


def recall(key: str, default=_NOTHING):
    """What an earlier grade cell of this notebook remembered under ``key``: ``default`` if it did not
    (without one, the test fails: the exercise it builds on did not run)."""
    if key not in _STATE["memory"]:
        if default is not _NOTHING:
            return default
        raise AssertionError("an earlier exercise of this notebook, which this one builds on, did not run")
    return _STATE["memory"][key]


def calls(func, arglist) -> list:
    """``[func(*args) for args in arglist]`` (items may also be ``(args, kwargs)``), in one round trip
    when ``func`` is a student function under the grader. The first exception propagates."""
    if getattr(type(func), "l5_batches_calls", False):
        return func.calls(list(arglist))
    out = []
    for item in arglist:
        args, kwargs = split_call(item)
        out.append(func(*args, **kwargs))
    return out


def split_call(item) -> tuple:
    """One item of a batch as ``(args, kwargs)``: an ``(args, kwargs)`` pair, a tuple of arguments, or one argument."""
    if isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], (tuple, list)) \
            and isinstance(item[1], dict):
        return tuple(item[0]), item[1]
    return (tuple(item) if isinstance(item, (tuple, list)) else (item,)), {}


def own_work(what: str) -> None:
    """Fail if the grader read in the answer cells that ``what`` uses the course's own answer."""
    reason = _STATE["own_answers"].get(what)
    if reason:
        raise AssertionError(f"{what} earns no points: {reason}")


_own_answer = own_work


def no_library(func, *args, what: str = "the function", modules=("lecture5",), allowed=(), **kwargs):
    """Call ``func(*args, **kwargs)`` and fail if it is the course's own answer; return its result.

    Examples
    --------
    >>> no_library(abs, -2.0, what="abs")
    2.0
    >>> import lecture5
    >>> no_library(lecture5.discounted_return, [1.0], 0.5, what="discounted_return")
    Traceback (most recent call last):
    ...
    AssertionError: discounted_return uses lecture5's own implementation
    """
    _own_answer(what)
    result, names = library_calls(func, *args, modules=modules, allowed=allowed, **kwargs)
    if names:
        raise AssertionError(f"{what} uses lecture5's own implementation")
    return result


def no_library_calls(func, arglist, *, what: str, modules=("lecture5",), allowed=()) -> list:
    """:func:`no_library` for many calls, in one round trip under the grader."""
    _own_answer(what)
    remote = getattr(func, "__l5_spied__", None)
    if remote is not None:
        results, names = remote(list(arglist), modules=modules, allowed=allowed)
    else:
        results, names = [], []
        for item in arglist:
            args, kwargs = split_call(item)
            result, found = library_calls(func, *args, modules=modules, allowed=allowed, **kwargs)
            results.append(result)
            names += found
    if names:
        raise AssertionError(f"{what} uses lecture5's own implementation")
    return results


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

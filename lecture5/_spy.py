"""The one library-call spy: which course functions a call entered.

The self-checks (in a student's kernel) and the hidden tests (run on the masters by
nbval) use it directly. Under the grader a student's function is a proxy of the kernel
(:class:`lecture5.grading.judge.KernelFunction`); it carries ``__l5_spied__``, and the
question goes to the kernel, whose answer the grader checks (see
:mod:`lecture5.grading.bridge`).

A function counts if its code is in the ``lecture5`` package, its module is one of
``modules`` or inside one, and its name is not in ``allowed``. The self-checks' chapter
modules count; only the machinery that makes the call (``lecture5.checks.core``, this
module, ``lecture5.grading``) does not.
"""

from __future__ import annotations

import os
import sys
import threading

__all__ = ["counts", "library_calls", "exempt"]

_PACKAGE = os.path.dirname(os.path.abspath(__file__)) + os.sep
_NOT_COUNTED = (os.path.join(_PACKAGE, "grading") + os.sep,)
_NOT_COUNTED_FILES = (os.path.join(_PACKAGE, "checks", "core.py"), os.path.abspath(__file__))


#: Code objects the spy does not look into while they run (course functions a check put in a
#: student's function's place on purpose; see :func:`exempt`).
_EXEMPT: set = set()
_INSIDE = threading.local()


def exempt(func):
    """A context manager: while it is active, calls of the course function ``func`` do not count."""
    import contextlib

    @contextlib.contextmanager
    def active():
        code = getattr(func, "__code__", None)
        added = code is not None and code not in _EXEMPT
        if added:
            _EXEMPT.add(code)
        try:
            yield
        finally:
            if added:
                _EXEMPT.discard(code)
    return active()


def _counted_file(path: str) -> bool:
    """Code from this file may count: it is lecture5's, and not the machinery that makes the call."""
    return path.startswith(_PACKAGE) and not path.startswith(_NOT_COUNTED) and path not in _NOT_COUNTED_FILES


def counts(frame, modules, allowed) -> str | None:
    """``"module.function"`` if entering ``frame`` is a call into the library that counts, else None.

    With ``"lecture5"`` among ``modules``, any code from lecture5's own files counts, even
    when re-bound under another module's name.
    """
    code = frame.f_code
    if code.co_name in allowed or not _counted_file(code.co_filename):
        return None
    mod = frame.f_globals.get("__name__", "") or ""
    if not isinstance(mod, str):
        mod = ""
    wanted = tuple(modules) + ("lecture5.checks",)
    if "lecture5" in wanted or any(mod == m or mod.startswith(m + ".") for m in wanted):
        return f"{mod}.{code.co_name}"
    return None


def library_calls(func, *args, modules=("lecture5",), allowed=(), **kwargs):
    """Run ``func(*args, **kwargs)``; return ``(result, names)`` of the library functions it entered.

    Names come back as ``"module.function"``, sorted, without repeats; exceptions from
    ``func`` propagate. Threads the call starts are watched too.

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
    remote = getattr(func, "__l5_spied__", None)
    if remote is not None:
        results, names = remote([(args, kwargs)], modules=modules, allowed=allowed)
        return results[0], sorted(set(names))
    seen = set()

    # sys.settrace calls ``spy`` only when a frame of Python code is entered (C functions, lines and
    # returns cost nothing: returning None leaves the frame untraced). sys.setprofile, which calls
    # back on every C call and return too, made a spied rollout loop three times slower.
    # Code from files outside what may count (numpy's, the student's) is looked at once.
    outside = set()

    def spy(frame, event, arg):
        code = frame.f_code
        if code in outside or getattr(_INSIDE, "frame", None) is not None:
            return None
        if code in _EXEMPT:
            _INSIDE.frame = frame
            frame.f_trace_lines = False
            return leave   # this frame's own tracer: its "return" ends the exemption
        if not _counted_file(code.co_filename):
            outside.add(code)
            return None
        hit = counts(frame, modules, allowed)
        if hit:
            seen.add(hit)
        return None

    def leave(frame, event, arg):
        if event == "return" and getattr(_INSIDE, "frame", None) is frame:
            _INSIDE.frame = None
        return leave

    previous, previous_threads = sys.gettrace(), threading.gettrace()
    threading.settrace(spy)
    sys.settrace(spy)
    try:
        result = func(*args, **kwargs)
    finally:
        sys.settrace(previous)
        threading.settrace(previous_threads)
    return result, sorted(seen)

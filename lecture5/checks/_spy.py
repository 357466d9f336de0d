"""Which of lecture5's own functions does a student's function call? (for the self-checks)

The self-checks use this to tell a student that an answer which calls the
library's implementation will earn no points. (The graded hidden tests carry
their own spy: they never trust code a student could have replaced.)
"""

from __future__ import annotations

import os
import sys

__all__ = ["library_calls"]

_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + os.sep
_CHECKS = os.path.dirname(os.path.abspath(__file__)) + os.sep


def library_calls(func, *args, modules=("lecture5",), allowed=(), **kwargs):
    """Run ``func(*args, **kwargs)``; return ``(result, names)`` of the library functions it entered.

    A function counts if its module is one of ``modules`` or inside one of
    them; with the default ``("lecture5",)``, any code from lecture5's own files
    counts too, even when it was re-bound under another module's name. The
    checks themselves (``lecture5.checks``) and functions named in ``allowed``
    never count. Names come back as ``"module.function"``, sorted, without
    repeats. Exceptions from ``func`` propagate.
    """
    whole_package = "lecture5" in modules
    seen = []

    def spy(frame, event, arg):
        if event != "call" or frame.f_code.co_name in allowed:
            return
        mod = frame.f_globals.get("__name__", "") or ""
        path = frame.f_code.co_filename
        if mod.startswith("lecture5.checks") or path.startswith(_CHECKS):
            return
        if any(mod == m or mod.startswith(m + ".") for m in modules) or (
                whole_package and path.startswith(_PACKAGE)):
            seen.append(f"{mod}.{frame.f_code.co_name}")

    previous = sys.getprofile()
    sys.setprofile(spy)
    try:
        result = func(*args, **kwargs)
    finally:
        sys.setprofile(previous)
    return result, sorted(set(seen))

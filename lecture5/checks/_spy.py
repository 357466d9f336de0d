"""Which of lecture5's own functions does a student's function call? (for the self-checks)"""

from __future__ import annotations

import os
import sys

__all__ = ["library_calls"]

_LIB = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + os.sep


def library_calls(func, *args, **kwargs):
    """Run ``func(*args, **kwargs)``; return ``(result, names)`` of the lecture5 functions it entered."""
    seen = []

    def spy(frame, event, arg):
        if event == "call" and frame.f_code.co_filename.startswith(_LIB):
            seen.append(frame.f_code.co_name)

    previous = sys.getprofile()
    sys.setprofile(spy)
    try:
        result = func(*args, **kwargs)
    finally:
        sys.setprofile(previous)
    return result, sorted(set(seen))

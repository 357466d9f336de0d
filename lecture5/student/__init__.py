"""The student side: what runs in a student's Jupyter, without nbgrader (Binder, the student copy).

One module per job of the hand-in, each importing only the standard library and the course's
notebook reader (:mod:`lecture5.notebook`) at import time, and never :mod:`lecture5.grading`:

- :mod:`~lecture5.student.names` — the one naming rule (``safe_name``, the zip's name);
- :mod:`~lecture5.student.manifest` — the chapters of the course, their notebooks and grade ids;
- :mod:`~lecture5.student.find` — the one chapter matcher (exact name, then content, then
  name), and the chapter notebooks of a folder;
- :mod:`~lecture5.student.run` — each chapter's visible self-checks in a fresh nbclient kernel;
- :mod:`~lecture5.student.table` — the exercises' states and the progress table;
- :mod:`~lecture5.student.form` — the notebook's login form, the download link, Binder detection;
- :mod:`~lecture5.student.login` — one login for the personal numbers and the hand-in (``l5.login``);
- :mod:`~lecture5.student.pack` — the hand-in: check, print, write ``lecture5-handin-<name>.zip``;
- :mod:`~lecture5.student.cli` — ``python3 run.py handin``.

The self-checks (:mod:`lecture5.checks`) run in the student's kernel too. The grader's intake
uses this package's naming rule and chapter matcher, so that a student and a TA see a file as
the same chapter.

The package itself is callable: ``l5.student()`` is :func:`lecture5.student.login.student`, the
login that sets the student's personal numbers.
"""

import sys as _sys
import types as _types

from .find import match_chapters
from .manifest import chapters
from .names import ZIP_PREFIX, handin_student, safe_name, zip_name
from .login import login
from .pack import handin
from .run import check_progress
from .table import NOT_TRIED, NOT_YET, PASSED, ChapterProgress, Exercise, Progress

__all__ = ["handin", "login", "check_progress", "Progress", "ChapterProgress", "Exercise", "PASSED", "NOT_YET",
           "NOT_TRIED", "chapters", "match_chapters", "safe_name", "zip_name", "handin_student", "ZIP_PREFIX"]


class _CallableModule(_types.ModuleType):
    """``lecture5.student`` as a module that is also ``l5.student()``: the login in use."""

    def __call__(self) -> str:
        from .login import student

        return student()


_sys.modules[__name__].__class__ = _CallableModule

"""Small chapter notebooks of the tests' own, written the way the release writes a chapter:
per exercise a bold heading, an answer cell and a check cell over :mod:`lecture5.checks`."""

from __future__ import annotations

from types import SimpleNamespace

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

KERNEL = {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}}

CHECK = ("from lecture5.checks import fail, passed, require\n"
         "require(x{n}, 'x{n}')\n"
         "if x{n} != {n}:\n    fail('Exercise 1.{n}', 'look again')\n"
         "passed('Exercise 1.{n}')")


def meta(grade_id, **flags):
    """nbgrader metadata of a cell with ``grade_id``."""
    return {"nbgrader": {"grade_id": grade_id, "schema_version": 3, "locked": False, "solution": False,
                         "grade": False, **flags}}


def exercise(n, answer, check, points=1, prefix="ex"):
    """Exercise 1.n: heading, answer cell ``{prefix}-n``, check cell ``test-{prefix}-n``."""
    return [new_markdown_cell(f"**Exercise 1.{n} ({points} point{'s' if points != 1 else ''}).** Do it."),
            new_code_cell(answer, metadata=meta(f"{prefix}-{n}", solution=True)),
            new_code_cell(check, metadata=meta(f"test-{prefix}-{n}", grade=True, locked=True, points=points))]


def write_chapter(path, answers, extra=(), prefix="ex"):
    """A chapter whose exercise n passes when its answer sets ``x<n> = n``; written to ``path``."""
    cells = [new_markdown_cell("# Chapter 1 · test"), new_code_cell("import math")]
    for n, answer in enumerate(answers, 1):
        cells += exercise(n, answer, CHECK.format(n=n), prefix=prefix)
    cells += list(extra)
    nbformat.write(new_notebook(cells=cells, metadata=KERNEL), path)
    return path


@pytest.fixture
def chapter():
    """:func:`write_chapter`, for tests that build their own folders of chapters."""
    return write_chapter


@pytest.fixture
def build():
    """The builders of this file (``build.meta``, ``build.exercise``, ``build.chapter``,
    ``build.notebook``), for tests that write cells of their own."""
    return SimpleNamespace(meta=meta, exercise=exercise, chapter=write_chapter, check=CHECK,
                           notebook=lambda cells: new_notebook(cells=list(cells), metadata=KERNEL))


@pytest.fixture
def clean_env(monkeypatch):
    """No hand-in or grading switch set, no Jupyter session: as in a student's own terminal."""
    from lecture5.student.run import RUNNING

    for name in ("NBGRADER_EXECUTION", RUNNING, "JPY_SESSION_NAME"):
        monkeypatch.delenv(name, raising=False)
    return monkeypatch


@pytest.fixture(autouse=True)
def _no_login(monkeypatch):
    """The student side is tested as a student meets it: no login set (tests/conftest.py sets one for
    the notebooks); a test that needs one sets it."""
    monkeypatch.delenv("LECTURE5_STUDENT", raising=False)
    monkeypatch.delenv("JUPYTERHUB_USER", raising=False)

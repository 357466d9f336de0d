"""The hidden tests of chapters 3–5 on their own, without the self-checks in front of them.

In a grade cell the visible self-check runs first, so a wrong answer usually
fails there and the hidden tests are never reached. TAs grade on the hidden
tests, though, and a student can silence the self-checks. This module runs,
in-process and fast, only the hidden-test part of every grade cell against the
master's answers (all must pass) and against every wrong answer in
``tests/wrong_answers/`` (the hidden tests of that answer's grade cell must fail).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import course_grading as CG  # noqa: E402
from lecture5 import course, notebook  # noqa: E402

CHAPTERS = ["03_return", "04_values", "05_bellman"]


def _cells(stem):
    return notebook.cells(notebook.load(course.SOURCE / f"{stem}.ipynb"))


def _setup_namespace(cells):
    ns = {"__name__": "__main__"}
    src = next(c for c in cells if c.cell_type == "code").source
    exec("\n".join(line for line in src.splitlines() if not line.startswith("%")), ns)
    return ns


def _pairs(cells):
    """(answer id, answer source, the hidden tests of its grade cell) in notebook order:
    each grade cell follows its answer."""
    out, answer = [], None
    for cell in cells:
        if cell.is_solution:
            answer = cell
        elif cell.is_grade and answer is not None:
            out.append((answer.grade_id, answer.source, "\n".join(cell.lines(notebook.HIDDEN))))
            answer = None
    return out


def _run_hidden(stem, replacements):
    """Exec the setup, the answers (with replacements) and each hidden test; return failures by answer id."""
    cells = _cells(stem)
    ns = _setup_namespace(cells)
    failures = {}
    for answer_id, answer_src, hidden in _pairs(cells):
        src = replacements.get(answer_id, answer_src)
        try:
            exec(src, ns)
            exec(hidden, ns)
        except Exception as exc:  # noqa: BLE001 - any failure of the hidden tests counts
            failures[answer_id] = f"{type(exc).__name__}: {exc}"
    return failures


@pytest.mark.parametrize("stem", CHAPTERS)
def test_master_answers_pass_every_hidden_test(stem):
    assert _run_hidden(stem, {}) == {}


def _wrong_cases():
    for stem in CHAPTERS:
        for label, replacements in CG.wrong_answers(stem).items():
            yield pytest.param(stem, replacements, id=f"{stem}-{label}")


@pytest.mark.parametrize("stem, replacements", list(_wrong_cases()))
def test_hidden_tests_alone_reject_each_wrong_answer(stem, replacements):
    failures = _run_hidden(stem, replacements)
    for answer_id in replacements:
        assert answer_id in failures, f"the hidden tests accept the wrong answer for {answer_id}"
    # a wrong answer in one cell must not break the grading of another
    assert set(failures) <= set(replacements), failures

"""The course executes, and the student notebooks are what the release step makes of the masters.

nbval runs every master (see ``addopts`` in pyproject.toml); this module adds
the checks nbval cannot make.
"""

from __future__ import annotations


import pytest

from lecture5 import course, notebook

from tests.notebooks.released import executed_student

MASTERS = course.masters()
pytestmark = pytest.mark.skipif(not MASTERS, reason="no master notebooks yet")


def test_student_notebooks_match_masters_and_leak_nothing():
    problems = course.check()
    assert not problems, "\n".join(problems)


def _role(cell):
    """``answer``, ``check`` (a grade cell) or ``plain``, as :class:`lecture5.notebook.Cell` reads it."""
    role = notebook.Cell(cell).role
    return {notebook.ANSWER: "answer", notebook.GRADE: "check"}.get(role, "plain")


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_student_notebook_runs_with_stubs_as_only_errors(path):
    """Top to bottom, the blank student notebook fails only where an answer is missing."""
    nb = executed_student(path.stem)
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        errors = [o for o in cell.outputs if o.output_type == "error"]
        role = _role(cell)
        where = f"{path.name} cell {i} ({role}: {cell.source[:60]!r})"
        if role == "plain":
            assert not errors, f"{where} raises {errors[0].ename}: {errors[0].evalue}"
        else:
            names = [e.ename for e in errors]
            if role == "check":
                assert names == ["NotImplementedError"], f"{where} must fail with NotImplementedError, got {names}"
            else:
                assert names in ([], ["NotImplementedError"]), f"{where} raises {names}"
            if errors:  # what lets nbval --nbval-lax pass on the release (and on the published copy)
                assert course.RAISES in cell.metadata.get("tags", []), f"{where} raises but is not tagged {course.RAISES}"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_master_is_stored_clean(path):
    nb = notebook.load(path)
    assert "widgets" not in nb["metadata"], "widget state stored in the master"
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            assert not cell["outputs"] and cell["execution_count"] is None, "outputs stored in the master"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_every_grade_cell_has_points_and_hidden_tests(path):
    cells = notebook.cells(notebook.load(path))
    checks = [c for c in cells if c.role == notebook.GRADE]
    answers = [c for c in cells if c.role == notebook.ANSWER]
    assert checks and answers, f"{path.name} has no exercise"
    for cell in checks:
        assert cell.points > 0, f"grade cell {cell.grade_id} has no points"
        assert cell.nbgrader.get("locked"), f"grade cell {cell.grade_id} is not locked"
        assert cell.lines(notebook.HIDDEN), f"grade cell {cell.grade_id} has no hidden tests"

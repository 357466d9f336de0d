"""The course executes, and the student notebooks are what the release step makes of the masters.

nbval runs every master (see ``addopts`` in pyproject.toml); this module adds
the checks nbval cannot make.
"""

from __future__ import annotations

import json

import nbformat
import pytest
from nbclient import NotebookClient

from lecture5 import course

MASTERS = course.masters()
pytestmark = pytest.mark.skipif(not MASTERS, reason="no master notebooks yet")


def test_student_notebooks_match_masters_and_leak_nothing():
    problems = course.check()
    assert not problems, "\n".join(problems)


def _role(cell):
    meta = cell.get("metadata", {}).get("nbgrader", {})
    if meta.get("solution"):
        return "answer"
    if meta.get("grade"):
        return "check"
    return "plain"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_student_notebook_runs_with_stubs_as_only_errors(path):
    """Top to bottom, the blank student notebook fails only where an answer is missing."""
    nb = nbformat.read(course.NOTEBOOKS / path.name, as_version=4)
    NotebookClient(nb, timeout=60, allow_errors=True, kernel_name="python3",
                   resources={"metadata": {"path": str(course.NOTEBOOKS)}}).execute()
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


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_master_is_stored_clean(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    assert "widgets" not in nb["metadata"], "widget state stored in the master"
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            assert not cell["outputs"] and cell["execution_count"] is None, "outputs stored in the master"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_every_grade_cell_has_points_and_hidden_tests(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    checks = [c for c in nb["cells"] if _role(c) == "check"]
    answers = [c for c in nb["cells"] if _role(c) == "answer"]
    assert checks and answers, f"{path.name} has no exercise"
    for cell in checks:
        meta = cell["metadata"]["nbgrader"]
        src = "".join(cell["source"])
        assert meta.get("points", 0) > 0, f"grade cell {meta['grade_id']} has no points"
        assert meta.get("locked"), f"grade cell {meta['grade_id']} is not locked"
        assert "BEGIN HIDDEN TESTS" in src, f"grade cell {meta['grade_id']} has no hidden tests"

"""``lecture5.notebook``: the one bytes reader (:func:`read_notebook`) and the one grade-id
extractor (:func:`grade_ids`), on small notebooks of their own and on the course's release."""

from __future__ import annotations

import json

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from lecture5 import course, notebook


def _meta(grade_id, **flags):
    return {"nbgrader": {"grade_id": grade_id, "schema_version": 3, **flags}}


@pytest.mark.parametrize("data, reason", [
    (b"", "is empty"),
    (b"  \n", "is empty"),
    (b"\xff\xfe\x00", "is not a notebook (not UTF-8 text)"),
    (b"{nope", "is not a notebook (invalid JSON)"),
    (b'{"a": 1}', "is not a notebook (JSON without notebook cells)"),
    (b'[1, 2]', "is not a notebook (JSON without notebook cells)"),
    (b'{"cells": "not a list"}', "is not a notebook (JSON without notebook cells)"),
])
def test_read_notebook_names_what_is_wrong(data, reason):
    assert notebook.read_notebook(data) == (None, reason)


def test_read_notebook_gives_nbformat_nodes_of_version_4():
    nb = new_notebook(cells=[new_code_cell("x = 1", metadata=_meta("ex-1", solution=True))])
    got, why = notebook.read_notebook(nbformat.writes(nb).encode())
    assert why is None and isinstance(got, nbformat.NotebookNode)
    assert got.nbformat == 4 and got.cells[0].source == "x = 1"   # attribute access: a node, not a dict


def test_read_notebook_reads_every_released_chapter():
    for path in sorted(course.NOTEBOOKS.glob("[0-9][0-9]_*.ipynb")):
        nb, why = notebook.read_notebook(path.read_bytes())
        raw = json.loads(path.read_text(encoding="utf-8"))   # sources as lists of lines
        assert why is None and [c.source for c in notebook.cells(nb)] == [c.source for c in notebook.cells(raw)]
        assert notebook.grade_ids(nb) == notebook.grade_ids(raw), path.name


def test_grade_ids_keep_cell_order_and_filter_by_role():
    nb = new_notebook(cells=[
        new_markdown_cell("**Exercise 1 (1 point)**"),
        new_code_cell("x = None", metadata=_meta("ex-1", solution=True)),
        new_code_cell("check(x)", metadata=_meta("test-1", grade=True, points=1)),
        new_code_cell("print(1)", metadata=_meta("", locked=True)),          # an empty id is no id
        new_code_cell("y = None", metadata=_meta("ex-2", solution=True, grade=True, points=1)),
        new_markdown_cell("notes", metadata=_meta("md-locked", locked=True)),
    ])
    assert notebook.grade_ids(nb) == ["ex-1", "test-1", "ex-2", "md-locked"]
    assert notebook.grade_ids(nb, roles=[notebook.ANSWER]) == ["ex-1", "ex-2"]
    assert notebook.grade_ids(nb, roles=[notebook.GRADE]) == ["test-1"]
    assert notebook.grade_ids(nb, roles=[notebook.LOCKED]) == ["md-locked"]
    assert notebook.grade_ids({"cells": []}) == []


def test_grade_ids_are_the_same_in_master_and_release():
    masters = {p.name: p for p in course.masters()}
    if not masters:
        pytest.skip("no masters (the student copy)")
    for path in sorted(course.NOTEBOOKS.glob("[0-9][0-9]_*.ipynb")):
        assert notebook.grade_ids(notebook.load(path)) == notebook.grade_ids(notebook.load(masters[path.name]))

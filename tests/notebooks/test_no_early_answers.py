"""No graded answer is on screen before its exercise.

The released notebooks are executed as a student first opens them, every answer cell
still blank, in chapter order. Every number a graded answer takes in its master (a hand
answer, an estimate, the entries of a returned array) is then looked for in what the
student has seen before reaching that exercise: the outputs and the prose of the earlier
cells of its chapter, including the text drawn into figures and the simulations' widgets, and
everything of the earlier chapters. A number counts as shown when it is written with
three or more significant digits and agrees with the answer to the digits written
(``0.458`` shows 0.45803; ``0.46`` and ``250`` show nothing).
"""

from __future__ import annotations

import ast
import contextlib
import copy
import functools
import io
import numbers
import os
import re

import nbformat
import numpy as np
import pytest

from lecture5 import course, notebook

from tests.checks.inprocess import without_magics
from tests.notebooks.released import DRAWN as _DRAWN, executed_student

MASTERS = course.masters()
pytestmark = pytest.mark.skipif(not MASTERS, reason="no master notebooks yet")

_NUMBER = re.compile(r"(?<![\d.])[-+−]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\d])")


def _assigned(source: str) -> list[str]:
    """The answer names of an answer cell: what it binds at top level outside its solution
    region, as the blank notebook does (``G_by_hand = None``); a function exercise has none."""
    code = notebook.python_source(source)
    lines = code.splitlines()
    visible = set(notebook.visible_lines(source))
    names = []
    for node in ast.parse(code).body:
        if lines[node.lineno - 1] not in visible:
            continue
        targets = node.targets if isinstance(node, ast.Assign) else (
            [node.target] if isinstance(node, (ast.AnnAssign, ast.AugAssign)) else [])
        for target in targets:
            for leaf in ast.walk(target):
                if isinstance(leaf, ast.Name) and leaf.id not in names:
                    names.append(leaf.id)
    return names


def _flat(value) -> list[float]:
    """The numbers of an answer value: a number, or a short numeric list or array; else none."""
    if isinstance(value, bool) or value is None:
        return []
    if isinstance(value, numbers.Real):
        return [float(value)]
    if isinstance(value, (list, tuple, np.ndarray)):
        arr = np.asarray(value)
        if arr.dtype.kind in "fiu" and 0 < arr.size <= 64:
            return [float(x) for x in arr.ravel()]
    return []


@functools.cache
def graded_answers(stem: str) -> dict[str, list[float]]:
    """``{grade_id: numbers}``: what each answer cell of the master binds, executed.

    The master runs in this process, its cells in order in one namespace, as under the grader
    (``NBGRADER_EXECUTION=autograde``: no simulation is built, and no answer depends on one);
    grade cells are left out (they bind nothing in a student's kernel).
    """
    import matplotlib.pyplot as plt

    saved = os.environ.get("NBGRADER_EXECUTION")
    os.environ["NBGRADER_EXECUTION"] = "autograde"
    ns, found = {"__name__": "__main__"}, {}
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            for cell in notebook.cells(notebook.load(course.SOURCE / f"{stem}.ipynb")):
                if cell.cell_type != "code" or cell.is_grade:
                    continue
                exec(without_magics(cell.source), ns)  # noqa: S102 - the course's own master, magics left out
                names = _assigned(cell.source) if cell.role == notebook.ANSWER else []
                if names:
                    found[cell.grade_id] = [v for name in names for v in _flat(ns.get(name))]
    finally:
        plt.close("all")
        if saved is None:
            os.environ.pop("NBGRADER_EXECUTION", None)
        else:
            os.environ["NBGRADER_EXECUTION"] = saved
    return found


def _strings(obj):
    if isinstance(obj, str):
        yield obj
    elif isinstance(obj, dict):
        for value in obj.values():
            yield from _strings(value)
    elif isinstance(obj, list):
        for value in obj:
            yield from _strings(value)


def seen_text(cell) -> str:
    """What a student reads of a cell: prose, printed and displayed text (images aside)."""
    if cell.cell_type == "markdown":
        return cell.source
    parts = []
    for out in cell.get("outputs", []):
        if out.output_type == "stream":
            parts.append(out.text)
        elif out.output_type in ("execute_result", "display_data"):
            parts += [v if isinstance(v, str) else "".join(v) for k, v in out.data.items()
                      if k.startswith("text/")]
        elif out.output_type == "error":
            parts.append(out.evalue)
    return "\n".join(parts)


def widget_text(nb) -> str:
    """The text the simulations put into their widgets (labels, HTML, output areas)."""
    state = nb.metadata.get("widgets", {}).get("application/vnd.jupyter.widget-state+json", {})
    return "\n".join(s for s in _strings(state.get("state", {})) if not s.startswith(("@jupyter", "jupyter-")))


def significant(token: str) -> int:
    digits = token.lstrip("+-−").split("e")[0].split("E")[0].replace(".", "").lstrip("0")
    return len(digits)


def shows(text: str, value: float) -> str | None:
    """The token of ``text`` that writes ``value`` with 3+ significant digits, if any."""
    for token in _NUMBER.findall(text):
        if significant(token) < 3 or "." not in token or "e" in token.lower():
            continue
        shown = float(token.replace("−", "-"))
        decimals = len(token.split(".")[1]) if "." in token else 0
        if abs(shown) > 0 and round(value, decimals) == shown:
            return token
    return None


def test_drawn_text_is_recorded():
    """The recorder sees what a figure says: chapter 0's simulation draws its read-out."""
    nb = executed_student(MASTERS[0].stem)
    drawn = [seen_text(c) for c in nb.cells if c.cell_type == "code"]
    assert any(_DRAWN in text and "γ" in text for text in drawn)


def test_shows_matches_written_digits():
    assert shows("G = +0.458 here", 0.45803) == "+0.458"
    assert shows("G = 0.46", 0.45803) is None          # two significant digits tell nothing
    assert shows("V = [0.312 0.458 0.62]", 0.4581) == "0.458"
    assert shows("ratio 8.05x", 8.0473) == "8.05"
    assert shows("ratio 8.05x", 8.06) is None
    assert shows("cell 458", 0.458) is None
    assert shows("after 250 steps", 250.3) is None        # a whole number is a count, not an answer


def has_three_digits(value: float) -> bool:
    """0.458 and 8.06 have three significant digits; 0.8, 20 and 1000 do not."""
    return significant(f"{abs(value):.6g}".rstrip("0").rstrip(".")) >= 3


def _answers_from(stems, upto: str):
    """(stem, grade_id, numbers) of every graded answer of chapter ``upto`` and the later ones."""
    for stem in stems[stems.index(upto):]:
        for grade_id, values in graded_answers(stem).items():
            kept = [v for v in values if has_three_digits(v)]
            if kept:
                yield stem, grade_id, kept


def early_answers(nb, stem: str, stems: list[str]) -> list[str]:
    """Where the executed chapter ``nb`` shows a graded answer of itself (before the exercise)
    or of a later chapter."""
    ids = [notebook.Cell(c).grade_id for c in nb.cells]
    widgets = widget_text(nb)
    problems = []
    for later, grade_id, values in _answers_from(stems, stem):
        # the cells a student has seen: all of an earlier chapter, the cells above the exercise in its own
        end = ids.index(grade_id) if later == stem else len(nb.cells)
        seen = [(i, seen_text(c)) for i, c in enumerate(nb.cells[:end])]
        if any(c.cell_type == "code" and "l5.widgets.show" in c.source for c in nb.cells[:end]):
            seen.append(("widgets", widgets))
        for value in values:
            for where, text in seen:
                token = shows(text, value)
                if token:
                    problems.append(f"{stem} cell {where} shows {token!r}, the answer of "
                                    f"{later} {grade_id} ({value:.6g})")
    return problems


def _three_digit_answers(stem):
    return [v for vs in graded_answers(stem).values() for v in vs if has_three_digits(v)]


def test_a_planted_answer_is_found():
    """The search can fail: a chapter's own answer printed above its exercise, and a later
    chapter's answer drawn into a figure of the first chapter, are both reported."""
    stems = [p.stem for p in MASTERS]
    with_answers = [s for s in stems if _three_digit_answers(s)]
    stem, later = with_answers[0], with_answers[-1]
    assert stems.index(later) > 0
    value = _three_digit_answers(stem)[0]
    nb = copy.deepcopy(executed_student(stem))
    assert early_answers(nb, stem, stems) == []
    planted = nbformat.v4.new_code_cell("print(x)")
    planted.outputs = [nbformat.v4.new_output("stream", name="stdout", text=f"x = {value:.3f}\n")]
    nb.cells.insert(1, planted)
    assert any(f"{value:.3f}" in p for p in early_answers(nb, stem, stems))
    value = _three_digit_answers(later)[0]
    drawn = nbformat.v4.new_code_cell("fig")
    drawn.outputs = [nbformat.v4.new_output("stream", name="stdout", text=f"{_DRAWN}title | y = {value:.4f}")]
    first = copy.deepcopy(executed_student(stems[0]))
    first.cells.append(drawn)
    assert any(f"{value:.4f}" in p for p in early_answers(first, stems[0], stems))


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_no_graded_answer_is_shown_before_its_exercise(path):
    problems = early_answers(executed_student(path.stem), path.stem, [p.stem for p in MASTERS])
    assert not problems, "\n".join(problems)

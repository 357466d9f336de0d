"""Masters run in-process with their grade cells cut down to the hidden tests: the runners that
several chapters' check tests share (nbgrader proves the same end to end in tests/grading/)."""

from __future__ import annotations

import os

from lecture5 import course, notebook
from lecture5.grading import hidden


def hidden_scores(stem, replacements=None, monkeypatch=None, whole_cell=False):
    """Run the master's code in one namespace; score each grade cell on its hidden tests only
    (``whole_cell``: on the visible self-check and the hidden tests, as nbgrader runs it)."""
    ns, scores, checked_by, pending = {"__name__": "__main__"}, {}, {}, None
    for cell in notebook.cells(notebook.load(course.SOURCE / f"{stem}.ipynb")):
        if cell.cell_type != "code":
            continue
        src = cell.source
        if replacements and cell.grade_id in replacements:
            src = replacements[cell.grade_id]
        src = without_magics(src)
        if not cell.nbgrader and ("new_figure" in src or "widgets.show" in src):
            continue   # drawing only
        if cell.is_solution:
            pending = cell.grade_id
        if cell.is_grade:
            checked_by[pending] = cell.grade_id
            hidden = src if whole_cell else "\n".join(notebook.region_lines(src, notebook.HIDDEN))
            try:
                exec(hidden, ns)
                scores[cell.grade_id] = cell.points
            except Exception:  # noqa: BLE001 - a failing hidden test scores 0
                scores[cell.grade_id] = 0
            continue
        try:
            exec(src, ns)
        except Exception:  # noqa: BLE001 - a broken answer cell is the student's loss
            if not cell.is_solution:
                raise
    return scores, checked_by


def _cells(stem):
    return notebook.cells(notebook.load(course.SOURCE / f"{stem}.ipynb"))


def _pairs(cells):
    """(answer's grade id, its source, the hidden tests) in order; a personal item's printout cell
    (``l5.personal.show``), which its answers read, comes in as ``(None, source, "")``."""
    out, answer = [], None
    for cell in cells:
        if cell.cell_type == "code" and not cell.is_solution and not cell.is_grade \
                and "l5.personal.show(" in cell.source:
            out.append((None, cell.source, ""))
        elif cell.is_solution:
            answer = cell
        elif cell.is_grade and answer is not None:
            out.append((answer.grade_id, answer.source, "\n".join(cell.lines(notebook.HIDDEN))))
            answer = None
    return out


def hidden_failures(stem, replacements):
    """Exec the setup and every answer (replaced where asked), then each hidden test; return failures."""
    cells = _cells(stem)
    ns = {"__name__": "__main__"}
    setup = next(c for c in cells if c.cell_type == "code").source
    exec(without_magics(setup), ns)
    failed = set()
    for grade_id, src, hidden in _pairs(cells):
        src = replacements.get(grade_id, src)
        try:
            exec(src, ns)
            exec(hidden, ns)
        except Exception:  # noqa: BLE001 - any failure counts
            failed.add(grade_id)
    return failed


def without_magics(source: str) -> str:
    """A cell as plain Python: magics (``%matplotlib inline``) dropped."""
    return "\n".join(line for line in source.splitlines() if not line.lstrip().startswith(("%", "!")))


def own_grade_cells(cells) -> dict[str, list[str]]:
    """``{answer id: [grade ids]}``: the grade cells between an answer cell and the next one, which
    grade that answer (``cells``: :class:`lecture5.notebook.Cell` s, in notebook order)."""
    own, answer = {}, None
    for cell in cells:
        if cell.is_solution:
            answer = cell.grade_id
            own.setdefault(answer, [])
        elif cell.is_grade and answer is not None:
            own[answer].append(cell.grade_id)
    return own


def run_hidden(stem: str, replacements: dict) -> tuple[dict, list]:
    """Run the master with ``replacements``, every grade cell cut down to its hidden tests, as a kernel
    would run its cells in order (``NBGRADER_EXECUTION=autograde``: simulations are not built; the
    caller restores the variable); return ({grade id: (answer id, failure)}, [grade ids run]).

    With replacements the run ends after the last grade cell of a replaced answer: what the
    tests ask is that those fail and no grade cell before them does, and later cells change
    neither (a cell sees only what ran before it). The grade cells before the first replaced
    answer are not run either, unless they remember something for a later one
    (:func:`lecture5.grading.hidden.remember`): they come before every replaced cell, so they grade
    the master's own answers, which :func:`test_master_answers_pass_every_hidden_test` runs whole
    (chapter 4's Monte Carlo test alone is two seconds of every run of its later exercises).
    """
    os.environ["NBGRADER_EXECUTION"] = "autograde"  # simulations are not built, as under the grader
    hidden.begin_notebook()   # a new notebook: nothing remembered from another one
    ns = {"__name__": "__main__"}
    failures, graded, answer = {}, [], None
    cells = notebook.cells(notebook.load(course.SOURCE / f"{stem}.ipynb"))
    own = own_grade_cells(cells)
    left = {g for a in replacements for g in own.get(a, [])} if replacements else None
    before_first = bool(replacements)
    for cell in cells:
        if left is not None and not left:
            break
        if cell.cell_type != "code":
            continue
        if cell.is_solution:
            answer = cell.grade_id
            source = replacements.get(answer, cell.source)
            before_first = before_first and answer not in replacements
        elif cell.is_grade:
            if before_first and "remember(" not in cell.source:
                continue
            graded.append(cell.grade_id)
            try:
                exec(without_magics("\n".join(cell.lines(notebook.HIDDEN))), ns)  # noqa: S102
            except Exception as exc:  # noqa: BLE001 — any failure of the hidden tests counts
                failures[cell.grade_id] = (answer, f"{type(exc).__name__}: {exc}")
            if left is not None:
                left.discard(cell.grade_id)
            continue
        else:
            source = cell.source
        try:
            exec(without_magics(source), ns)  # noqa: S102
        except Exception:  # noqa: BLE001 — like nbgrader, an error outside a grade cell costs nothing by itself
            pass
    import matplotlib.pyplot as plt

    plt.close("all")
    return failures, graded

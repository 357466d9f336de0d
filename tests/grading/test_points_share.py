"""Where the points are: at most a quarter can be earned without understanding (issue 20, part 3).

Every graded cell of the masters is classified from the masters themselves, never from a list
kept by hand: the answer cell that a grade cell checks (the nearest answer cell above it) is

* ``code`` when it asks for a function (its ``def`` line stands outside the solution: a code lab);
* ``personal`` when the grade cell's hidden tests recompute the submitter's own numbers
  (they import :mod:`lecture5.personal`);
* ``choice`` when its solution binds letters (a multiple-choice question, a prediction, a
  diagnosis by letters): retried until right, or committed to;
* ``value`` otherwise: a number or array that everyone shares, copied from a classmate as easily.

``choice`` and ``value`` are what a student earns by retrying, committing, or copying a classmate's
letters and numbers. Together they may hold at most 25% of the points.
"""

from __future__ import annotations

import ast

import pytest

from lecture5 import course, notebook

MASTERS = course.masters()
pytestmark = pytest.mark.skipif(not MASTERS, reason="no master notebooks yet")
COPYABLE = ("choice", "value")
LIMIT = 0.25


def _binds_letters(code: str) -> bool:
    tree = ast.parse(code)
    values = [node.value for node in tree.body if isinstance(node, (ast.Assign, ast.AnnAssign))]
    if not values:
        return False

    def letters(v):
        if isinstance(v, ast.Constant):
            return isinstance(v.value, str)
        if isinstance(v, ast.Dict):
            return all(letters(x) for x in v.values)
        return False
    return all(letters(v) for v in values if v is not None)


def kind_of(answer: notebook.Cell, grade: notebook.Cell) -> str:
    """The kind of one graded item (see the module's docstring)."""
    solution = "\n".join(notebook.region_lines(answer.source, notebook.SOLUTION))
    # a function exercise keeps its def line outside the solution (the release shows it); a value
    # answer computed by code in its solution (chapter 7's loop) is still a value a classmate can share
    if any(line.lstrip().startswith("def ") for line in notebook.visible_lines(answer.source)):
        return "code"
    hidden = "\n".join(notebook.region_lines(grade.source, notebook.HIDDEN))
    if "lecture5 import personal" in hidden or "lecture5.personal" in hidden:
        return "personal"
    import textwrap
    if _binds_letters(textwrap.dedent(solution)):
        return "choice"
    return "value"


def graded_items():
    """``[(chapter, grade id, kind, points)]`` of every grade cell of every master."""
    out = []
    for path in MASTERS:
        answer = None
        for cell in notebook.cells(notebook.load(path)):
            if cell.is_solution:
                answer = cell
            elif cell.is_grade and cell.points:
                assert answer is not None, f"{path.stem}: {cell.grade_id} checks no answer cell"
                out.append((path.stem, cell.grade_id, kind_of(answer, cell), cell.points))
    return out


def test_the_classification_sees_every_kind():
    kinds = {(gid, kind) for _, gid, kind, _ in graded_items()}
    for expected in [("test-return", "code"), ("test-return-hand", "value"), ("test-q-ch3", "choice"),
                     ("test-q-predict-closer", "choice"), ("test-my-return", "personal"),
                     ("test-clone-faults", "choice")]:
        assert expected in kinds, expected


def test_at_most_a_quarter_of_the_points_can_be_earned_by_retrying_committing_or_copying():
    items = graded_items()
    total = sum(p for *_, p in items)
    copyable = sum(p for _, _, kind, p in items if kind in COPYABLE)
    by_kind = {k: sum(p for _, _, kind, p in items if kind == k) for k in ("code", "personal", "choice", "value")}
    assert copyable / total <= LIMIT, f"{copyable:g} of {total:g} points are copyable: {by_kind}"
    assert by_kind["code"] + by_kind["personal"] >= 3 * copyable   # the bulk is code and personal work
    assert sum(1 for *_, kind, _ in items if kind == "personal") >= 8
    assert len({ch for ch, _, kind, _ in items if kind == "personal"}) >= 5


def test_every_graded_chapter_is_counted_the_last_two_included():
    """Each master with a grade cell is in the count, chapter 9 (the DAgger preview) and chapter 10 (the
    cheat sheet's self-test) too, and the personal items reach the DAgger preview."""
    items = graded_items()
    with_grades = {path.stem for path in MASTERS
                   if any(cell.is_grade and cell.points for cell in notebook.cells(notebook.load(path)))}
    counted = {ch for ch, *_ in items}
    assert counted == with_grades and len(counted) == len(MASTERS)
    last_two = [path.stem for path in MASTERS][-2:]
    assert all(any(ch == stem for ch, *_ in items) for stem in last_two)
    dagger = next(path.stem for path in MASTERS if path.stem.startswith("09_"))
    assert {kind for ch, _, kind, _ in items if ch == dagger} >= {"code", "personal", "choice"}

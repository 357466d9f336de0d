"""A student's first hour: how to answer is said before the first answer, every answer cell says it in a
few words, every chapter gives its time, and optional sections are marked and hold no points.

These read the masters only (no execution).
"""

from __future__ import annotations

import re

import pytest

import lecture5 as l5
from lecture5 import course, notebook

MASTERS = course.masters()
pytestmark = pytest.mark.skipif(not MASTERS, reason="no master notebooks yet")

_TIME = re.compile(r"\*Time: about (\d+) minutes")
_HEADING = re.compile(r"^## (.*)$", re.MULTILINE)
_GOING = "Going further (optional, ungraded)"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_the_first_cell_gives_the_time_and_names_optional_sections(path):
    cells = notebook.cells(notebook.load(path))
    first = cells[0].source
    assert _TIME.search(first), "the title cell gives an estimate: *Time: about N minutes ...*"
    has_optional = any(_GOING in c.source for c in cells if c.role == "markdown")
    if path.stem == "00_hallway":   # chapter 0 explains the convention for the whole course
        assert "Going further" in first and not has_optional
    else:
        assert ("Going further" in first) == has_optional, "the title cell names the Going further sections"


def test_the_graded_core_fits_about_three_hours():
    minutes = [int(_TIME.search(notebook.cells(notebook.load(p))[0].source).group(1)) for p in MASTERS]
    assert 150 <= sum(minutes) <= 200, minutes


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_going_further_sections_hold_no_points(path):
    optional = False
    for cell in notebook.cells(notebook.load(path)):
        if cell.role == "markdown":
            headings = _HEADING.findall(cell.source)
            if headings:
                optional = headings[-1].startswith(_GOING)
            for h in headings:
                if "Going further" in h:
                    assert h.startswith(_GOING), h
        assert not (optional and cell.role == notebook.GRADE), f"{cell.grade_id} sits in a Going further section"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_every_answer_cell_says_what_replaces_the_raise_line(path):
    for cell in notebook.cells(notebook.load(path)):
        if cell.role != notebook.ANSWER:
            continue
        visible = [line for line in notebook.visible_lines(cell.source) if "#" in line]
        assert any("raise line" in line for line in visible), f"{cell.grade_id}: no comment on how to answer"


def test_chapter_0_says_how_to_answer_before_its_first_answer_cell():
    cells = notebook.cells(notebook.load(course.SOURCE / "00_hallway.ipynb"))
    first = next(i for i, c in enumerate(cells) if c.role == notebook.ANSWER)
    before = "\n".join(c.source for c in cells[:first] if c.role == "markdown")
    for needed in ("raise NotImplementedError()", "check cell", "passed", "not yet", "hint"):
        assert needed in before, needed


def test_every_choice_of_chapter_10_says_set_it_to_one_letter():
    cells = notebook.cells(notebook.load(course.SOURCE / "10_cheat_sheet.ipynb"))
    for i, cell in enumerate(cells):
        m = re.match(r"(answer_\w+) = None", cell.source) if cell.role == notebook.ANSWER else None
        if m:
            question = next(c.source for c in reversed(cells[:i]) if c.role == "markdown")
            assert f"Set `{m.group(1)}` to one letter" in question, m.group(1)


def test_the_course_ends_on_its_summary_and_the_summary_names_dagger():
    """The DAgger preview comes before the cheat sheet; the cheat sheet is last, ends on the hand-in
    cell, and names DAgger as the ladder's last rung and as what comes next."""
    stems = [p.stem for p in course.masters()]
    assert stems[-2:] == ["09_dagger_preview", "10_cheat_sheet"], stems
    for path in course.masters():
        cells = notebook.cells(notebook.load(path))
        handins = [i for i, c in enumerate(cells) if "l5.handin(" in c.source]
        if path.stem == stems[-1]:
            assert handins == [len(cells) - 1], "the last chapter's last cell, and only it, hands in"
        else:
            assert not handins, f"{path.stem} has a hand-in cell; only the last chapter has one"
    nxt = next(c.source for c in cells if c.source.startswith("## What comes next"))
    assert "DAgger" in nxt and "chapter 9" in nxt
    assert any("**DAgger.**" in c.source for c in cells if c.role == "markdown"), "no DAgger rung in the summary"
    assert l5.plotting.ladder.LADDER[-1][0] == "DAgger"

"""The progress table: the counts, the saved times, the problems and the notes it prints."""

from __future__ import annotations

import datetime as dt
from pathlib import Path

import pytest

from lecture5.student import table as T

NOW = dt.datetime(2026, 12, 18, 15, 0).timestamp()


@pytest.mark.parametrize("seconds, said", [
    (0, "just now"), (89, "just now"), (90, "2 min ago"), (45 * 60, "45 min ago"),
    (90 * 60, "2 h ago"), (35 * 3600, "35 h ago"), (36 * 3600, "2 days ago"), (10 * 86400, "10 days ago"),
])
def test_ago(seconds, said):
    assert T.ago(seconds) == said


def _progress():
    ex = [T.Exercise("Exercise 3.1 (2 points)", "test-a", 2, T.PASSED),
          T.Exercise("Exercise 3.2 (1 point)", "test-b", 1, T.NOT_YET, "the check raised NameError"),
          T.Exercise("Question 3 (1 point)", "test-c", 1, T.NOT_TRIED)]
    three = T.ChapterProgress("03_return.ipynb", Path("x/03_return (1).ipynb"), NOW - 600, ex,
                              saved_as="03_return (1).ipynb")
    four = T.ChapterProgress("04_values.ipynb", Path("x/04_values.ipynb"), NOW - 3 * 86400, [],
                             problem="the kernel died while running this notebook (later cells did not run)")
    return T.Progress(Path("x"), [three, four, T.ChapterProgress("05_bellman.ipynb", problem="missing")])


def test_counts_per_state():
    progress = _progress()
    assert [progress.count(s) for s in (T.PASSED, T.NOT_YET, T.NOT_TRIED)] == [1, 1, 1]
    assert progress.chapters[0].count(T.PASSED) == 1 and progress.chapters[1].count(T.PASSED) == 0


def test_the_table_says_what_each_exercise_is_and_when_each_file_was_saved():
    lines = _progress().table(now=NOW).splitlines()
    saved = dt.datetime.fromtimestamp(NOW - 600).strftime("%Y-%m-%d %H:%M")
    assert lines[0] == f"03_return.ipynb   saved {saved} (10 min ago)   [saved as '03_return (1).ipynb']"
    assert lines[1].split() == ["Exercise", "3.1", "(2", "points)", "passed", "2", "pts"]
    assert lines[2].endswith("not yet    1 pt   (the check raised NameError)")
    assert lines[3].split()[-4:] == ["not", "tried", "1", "pt"]
    assert lines[4].startswith("04_values.ipynb   saved ") and lines[4].endswith("(3 days ago)")
    assert lines[5] == "  ! the kernel died while running this notebook (later cells did not run)"
    assert lines[6] == "05_bellman.ipynb   MISSING: not handed in"
    assert lines[7] == "1 passed, 1 not yet, 1 not tried, of 3 exercises in 2 of 3 chapters."
    assert "your grade comes from the TAs' tests" in lines[8] and len(lines) == 9


def test_the_states_line_up_in_one_column_whatever_the_labels():
    progress = _progress()
    progress.chapters[0].exercises[0].label = "Self-test 9 (a long label of many words) (3 points)"
    rows = [ln for ln in progress.table(now=NOW).splitlines() if ln.startswith("  ") and "!" not in ln]
    columns = {ln.index(state) for ln, state in zip(rows, ("passed", "not yet", "not tried"))}
    assert len(columns) == 1

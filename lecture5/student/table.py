"""What the hand-in's progress table shows, and how it prints.

Every exercise of every chapter is in one of three states, read from its check cell by
:mod:`lecture5.student.run`: :data:`PASSED`, :data:`NOT_YET` or :data:`NOT_TRIED`. The table
shows only what the self-checks already told the student; the grade comes from the TAs' tests.
"""

from __future__ import annotations

import datetime as _dt
import time
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["PASSED", "NOT_YET", "NOT_TRIED", "Exercise", "ChapterProgress", "Progress", "ago", "render"]

PASSED, NOT_YET, NOT_TRIED = "passed", "not yet", "not tried"


@dataclass
class Exercise:
    """One exercise: its heading (``Exercise 3.2 (3 points)``), its check cell's grade id, its state."""

    label: str
    grade_id: str
    points: float
    state: str = NOT_YET
    note: str = ""


@dataclass
class ChapterProgress:
    """One chapter file: where it was found, when it was saved, its exercises."""

    file: str
    path: Path | None = None
    saved: float | None = None
    exercises: list[Exercise] = field(default_factory=list)
    problem: str = ""            # missing, unreadable, the kernel died ...
    saved_as: str | None = None  # the other name it was handed in under

    def count(self, state: str) -> int:
        return sum(e.state == state for e in self.exercises)


@dataclass
class Progress:
    """Every chapter's progress, and the warnings about the folder."""

    folder: Path
    chapters: list[ChapterProgress]
    warnings: list[str] = field(default_factory=list)

    def count(self, state: str) -> int:
        return sum(ch.count(state) for ch in self.chapters)

    def table(self, now: float | None = None) -> str:
        """The progress table as text (:func:`render`)."""
        return render(self, time.time() if now is None else now)


def ago(seconds: float) -> str:
    """How long ago, as a person says it.

    >>> [ago(s) for s in (30, 600, 7200, 3 * 86400)]
    ['just now', '10 min ago', '2 h ago', '3 days ago']
    """
    if seconds < 90:
        return "just now"
    if seconds < 90 * 60:
        return f"{round(seconds / 60)} min ago"
    if seconds < 36 * 3600:
        return f"{round(seconds / 3600)} h ago"
    return f"{round(seconds / 86400)} days ago"


def _chapter_lines(ch: ChapterProgress, now: float, width: int) -> list[str]:
    if ch.path is None:
        return [f"{ch.file}   MISSING: not handed in"]
    stamp = _dt.datetime.fromtimestamp(ch.saved).strftime("%Y-%m-%d %H:%M")
    head = f"{ch.file}   saved {stamp} ({ago(now - ch.saved)})"
    if ch.saved_as:
        head += f"   [saved as {ch.saved_as!r}]"
    lines = [head] + ([f"  ! {ch.problem}"] if ch.problem else [])
    for e in ch.exercises:
        points = f"{e.points:g} pt" + ("" if e.points == 1 else "s")
        note = f"   ({e.note})" if e.note else ""
        lines.append(f"  {e.label:<{width}}{e.state:<11}{points}{note}")
    return lines


def render(progress: Progress, now: float) -> str:
    """The table: per chapter its file, when it was saved, and each exercise's state; then the counts.

    Examples
    --------
    >>> ch = ChapterProgress("03_return.ipynb", Path("03_return.ipynb"), saved=0.0,
    ...                      exercises=[Exercise("Exercise 3.1 (2 points)", "test-g", 2, PASSED)])
    >>> text = render(Progress(Path("."), [ch, ChapterProgress("04_values.ipynb")]), now=120.0)
    >>> print(text)  # doctest: +ELLIPSIS
    03_return.ipynb   saved ... (2 min ago)
      Exercise 3.1 (2 points)   passed     2 pts
    04_values.ipynb   MISSING: not handed in
    1 passed, 0 not yet, 0 not tried, of 1 exercises in 1 of 2 chapters.
    The self-checks are for you; your grade comes from the TAs' tests on the files you hand in.
    """
    width = max([len(e.label) for ch in progress.chapters for e in ch.exercises] + [24]) + 2
    lines = [line for ch in progress.chapters for line in _chapter_lines(ch, now, width)]
    n = sum(len(ch.exercises) for ch in progress.chapters)
    lines.append(f"{progress.count(PASSED)} passed, {progress.count(NOT_YET)} not yet, "
                 f"{progress.count(NOT_TRIED)} not tried, of {n} exercises in "
                 f"{sum(ch.path is not None for ch in progress.chapters)} of {len(progress.chapters)} chapters.")
    lines.append("The self-checks are for you; your grade comes from the TAs' tests on the files you hand in.")
    return "\n".join(lines)

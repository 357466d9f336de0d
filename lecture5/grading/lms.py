"""Import-ready grades for the LMS, with the LMS's own roster export as the template.

``lecture5-grade … --lms canvas --roster gradebook_export.csv`` writes ``OUT/lms-canvas.csv``;
``--lms moodle --roster grades_export.csv`` writes ``OUT/lms-moodle.csv``. The output is the
roster itself, every column and row in its order, with one column filled in: the score of
this assignment. The formats are described, with the LMS pages that define them, in
docs/ta-guide.md (§ 7).

The rules:

* the score goes in ``column``: by default the roster's first column whose name starts with
  "Lecture 5" (for Moodle, also after its item-type prefix, ``Assignment: Lecture 5 …``),
  else a new last column ``Lecture 5``;
* a grader student id is matched with the roster's key columns (Canvas: ``SIS Login ID``,
  then ``SIS User ID``; Moodle: ``Username``, ``Email address``, ``ID number``), or only with
  ``roster_key``; ids compare case-insensitively and as the grader spells ids
  (``Jane Doe`` → ``Jane-Doe``);
* a roster student with no submission gets an explicit blank, and is listed as *missing*;
* a submission with no roster row (or with two) is listed as *unmatched*, never dropped;
* a score that needs a decision (``not-gradable``, ``pending``) stays blank, and is listed;
* Canvas's ``Points Possible`` row (and any row without a student id) is kept as it is; in a
  new column it gets the assignment's maximum score.

Examples
--------
>>> import io
>>> from lecture5.grading.results import Status, StudentRecord
>>> roster = Roster.parse(io.StringIO(
...     'Student,ID,SIS User ID,SIS Login ID,Section,Lecture 5 (1234)\\r\\n'
...     '    Points Possible,,,,,34\\r\\n'
...     '"Doe, Jane",11,S1,jdoe,A,\\r\\n'), "canvas")
>>> result = fill(roster, [StudentRecord("jdoe", Status.GRADED, 30.5, 34.0)])
>>> [row[-1] for row in result.rows], result.column
(['34', '30.5'], 'Lecture 5 (1234)')
"""

from __future__ import annotations

import csv
import io
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from .intake import IntakeError, safe_student_id
from .results import Status, StudentRecord

__all__ = ["LMS", "Roster", "RosterError", "LmsResult", "fill", "write", "report"]

#: Per LMS: the key columns tried in order, the file name, how a row that holds no student looks.
LMS = {
    "canvas": {"keys": ("SIS Login ID", "SIS User ID"), "file": "lms-canvas.csv"},
    "moodle": {"keys": ("Username", "Email address", "ID number"), "file": "lms-moodle.csv"},
}
DEFAULT_PREFIX = "Lecture 5"
_NEEDS_DECISION = (Status.NOT_GRADABLE, Status.PENDING)


class RosterError(ValueError):
    """The roster cannot be used as the template (names what was expected)."""


def _norm(value: str) -> str:
    """A key as the grader's student ids are spelled, case-folded: ``Jane Doe`` → ``jane-doe``."""
    try:
        return safe_student_id(value).casefold()
    except IntakeError:
        return ""


@dataclass
class Roster:
    """An LMS export: its header, its rows (lists of cells), its dialect, the LMS it is for."""

    lms: str
    header: list[str]
    rows: list[list[str]]
    delimiter: str = ","
    bom: bool = False
    path: Path | None = None

    @classmethod
    def read(cls, path, lms: str) -> "Roster":
        path = Path(path)
        try:
            raw = path.read_bytes()
        except OSError as exc:
            raise RosterError(f"cannot read the roster {path}: {exc.strerror}") from None
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError:
            raise RosterError(f"the roster {path} is not UTF-8 text; export it from the LMS as CSV "
                              "(UTF-8)") from None
        roster = cls.parse(io.StringIO(text, newline=""), lms, name=str(path))
        roster.bom, roster.path = raw.startswith(b"\xef\xbb\xbf"), path
        return roster

    @classmethod
    def parse(cls, fh, lms: str, name: str = "the roster") -> "Roster":
        if lms not in LMS:
            raise RosterError(f"unknown LMS {lms!r}; expected one of {', '.join(sorted(LMS))}")
        text = fh.read()
        first = text.splitlines()[0] if text.strip() else ""
        if not first:
            raise RosterError(f"{name} is empty; expected the {lms} export with a header row")
        delimiter = max(",;\t", key=first.count)
        rows = list(csv.reader(io.StringIO(text, newline=""), delimiter=delimiter))
        header, rows = rows[0], [r for r in rows[1:] if any(c.strip() for c in r)]
        keys = [k for k in LMS[lms]["keys"] if k in header]
        if not keys:
            raise RosterError(f"{name} has none of the {lms} key columns "
                              f"{', '.join(LMS[lms]['keys'])}; its columns are {', '.join(header)}. "
                              f"Export the gradebook from {lms} again, or name the key with --roster-key")
        width = len(header)
        rows = [r + [""] * (width - len(r)) if len(r) < width else r for r in rows]
        return cls(lms, header, rows, delimiter)

    def default_column(self) -> str:
        """The first column named ``Lecture 5…`` (Moodle: also after ``Type: ``), else ``Lecture 5``."""
        for col in self.header:
            bare = col.split(": ", 1)[1] if self.lms == "moodle" and ": " in col else col
            if col.startswith(DEFAULT_PREFIX) or bare.startswith(DEFAULT_PREFIX):
                return col
        return DEFAULT_PREFIX

    def key_columns(self, roster_key: str | None) -> list[str]:
        if roster_key:
            if roster_key not in self.header:
                raise RosterError(f"--roster-key {roster_key!r} is not a column of the roster; "
                                  f"its columns are {', '.join(self.header)}")
            return [roster_key]
        return [k for k in LMS[self.lms]["keys"] if k in self.header]

    def is_student(self, row: list[str], keys: list[str]) -> bool:
        """A row with a value in a key column (Canvas's ``Points Possible`` row has none)."""
        return any(row[self.header.index(k)].strip() for k in keys)


@dataclass
class LmsResult:
    """What :func:`fill` made: the rows to write, and the lists a TA must see."""

    lms: str
    column: str
    header: list[str]
    rows: list[list[str]]
    filled: list[str] = field(default_factory=list)       # student ids whose score went in
    missing: list[str] = field(default_factory=list)      # roster rows without a submission
    unmatched: list[str] = field(default_factory=list)    # submissions without (one) roster row
    undecided: list[str] = field(default_factory=list)    # not-gradable / pending: left blank
    notes: list[str] = field(default_factory=list)


def _score(value: float) -> str:
    return f"{round(value, 4):g}"


def _who(roster: Roster, row: list[str]) -> str:
    """How a roster row is named in a list: its name column and its keys."""
    name_col = next((c for c in ("Student", "First name") if c in roster.header), None)
    parts = []
    if name_col:
        name = row[roster.header.index(name_col)]
        if name_col == "First name" and "Last name" in roster.header:
            name = f"{name} {row[roster.header.index('Last name')]}"
        parts.append(name.strip())
    keys = [f"{k} {row[roster.header.index(k)]}" for k in LMS[roster.lms]["keys"]
            if k in roster.header and row[roster.header.index(k)].strip()]
    return " · ".join(parts + keys) or "a row without name or id"


def _key_index(rows: list[list[str]], header: list[str], keys: list[str],
               student_rows: list[int]) -> list[dict[str, list[int]]]:
    """Per key column, in order: normalized key value → the roster rows that hold it."""
    index: list[dict[str, list[int]]] = []
    for k in keys:
        ki = header.index(k)
        by_value: dict[str, list[int]] = {}
        for i in student_rows:
            value = _norm(rows[i][ki])
            if value:
                by_value.setdefault(value, []).append(i)
        index.append(by_value)
    return index


def _other_rows(result: LmsResult, col: int, new_column: bool, student_rows: list[int],
                max_score: float | None) -> None:
    """Blank every student's cell; fill or check the ``Points Possible`` row."""
    for i, row in enumerate(result.rows):
        if i in student_rows:
            row[col] = ""  # an explicit blank until a submission fills it
        elif row[0].strip() == "Points Possible" and max_score is not None:
            if new_column:
                row[col] = _score(max_score)
            elif row[col].strip():
                try:
                    possible = float(row[col])
                except ValueError:
                    continue
                if abs(possible - max_score) > 1e-9:
                    result.notes.append(f"the LMS column {result.column!r} is out of {row[col]} points, "
                                        f"the grader's scores out of {_score(max_score)}: check the "
                                        "assignment's points in the LMS")


def fill(roster: Roster, records: list[StudentRecord], column: str | None = None,
         roster_key: str | None = None) -> LmsResult:
    """The roster with ``column`` filled from ``records`` (see the module's rules)."""
    column = column or roster.default_column()
    keys = roster.key_columns(roster_key)
    header = list(roster.header)
    new_column = column not in header
    if new_column:
        header.append(column)
    col = header.index(column)
    rows = [list(r) + ([""] if new_column else []) for r in roster.rows]
    result = LmsResult(roster.lms, column, header, rows)
    student_rows = [i for i, r in enumerate(rows) if roster.is_student(r, keys)]
    index = _key_index(rows, header, keys, student_rows)
    max_scores = {r.max_score for r in records if r.max_score}
    _other_rows(result, col, new_column, student_rows, max(max_scores) if max_scores else None)
    matches = []  # (key priority, student, record, row hits)
    for rec in records:
        sid, hits, priority = _norm(rec.student), [], len(index)
        for priority, by_value in enumerate(index):
            hits = by_value.get(sid, [])
            if hits:
                break
        matches.append((priority, rec.student.casefold(), rec, hits))
    taken: dict[int, str] = {}
    # a match on an earlier key column (Canvas's login before its SIS id) claims a row first
    for _, _, rec, hits in sorted(matches, key=lambda m: m[:2]):
        if len(hits) != 1:
            why = "no roster row" if not hits else f"{len(hits)} roster rows match it"
            score = _score(rec.score) if rec.score is not None else "blank"
            result.unmatched.append(f"{rec.student} ({why}; score {score}, status {rec.status.value})")
            continue
        i = hits[0]
        if i in taken:
            result.unmatched.append(f"{rec.student} (its roster row, {_who(roster, rows[i])}, is already "
                                    f"{taken[i]}'s)")
            continue
        taken[i] = rec.student
        if rec.status in _NEEDS_DECISION or rec.score is None:
            result.undecided.append(f"{rec.student} [{rec.status.value}]: " + "; ".join(rec.problems))
            continue
        rows[i][col] = _score(rec.score)
        result.filled.append(rec.student)
    result.missing = [_who(roster, rows[i]) for i in student_rows if i not in taken]
    result.unmatched.sort(key=str.casefold)
    result.filled.sort(key=str.casefold)
    return result


def write(result: LmsResult, dest: Path, roster: Roster) -> None:
    """Write the filled roster like the export it came from (delimiter, BOM), atomically."""
    dest = Path(dest)
    fd, tmp = tempfile.mkstemp(dir=dest.parent, prefix=dest.name, suffix=".tmp")
    with os.fdopen(fd, "w", encoding="utf-8-sig" if roster.bom else "utf-8", newline="") as fh:
        writer = csv.writer(fh, delimiter=roster.delimiter)
        writer.writerow(result.header)
        writer.writerows(result.rows)
    os.replace(tmp, dest)


def report(result: LmsResult, dest: Path) -> str:
    """The lists a TA must read before the upload, as text."""
    lines = [f"{dest.name}: {len(result.filled)} scores in column {result.column!r}"]
    for title, items in (("missing (on the roster, no submission: left blank)", result.missing),
                         ("unmatched (a submission with no roster row: not in the file)", result.unmatched),
                         ("needs a decision (not-gradable or pending: left blank)", result.undecided),
                         ("notes", result.notes)):
        if items:
            lines.append(f"{len(items)} {title}:")
            lines += [f"  {item}" for item in items]
    return "\n".join(lines)

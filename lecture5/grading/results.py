"""Per-student records: kept on disk (resume), optionally in the gradebook DB (shards), exported as CSV.

One JSON record per student in ``OUT/state/<student>.json``, written atomically when the
student is finished, is what makes a run resumable: a rerun skips every student whose
record carries the same fingerprint (same files, same masters, same grader settings).

With ``--db URL`` the same records also go into a table of that database,
``lecture5_grading_results``, so that N shards grading into one PostgreSQL gradebook can
be exported together by one ``lecture5-grade --export-only --db URL``.
"""

from __future__ import annotations

import csv
import json
import os
import tempfile
import time
from dataclasses import dataclass, field, fields
from enum import Enum
from pathlib import Path

__all__ = ["Status", "ChapterState", "ChapterResult", "StudentRecord", "StateStore", "DbStore", "write_csv", "summary",
           "pending_record", "CSV_FIELDS"]

CSV_FIELDS = ["student", "status", "score", "max_score", "problems"]
TABLE = "lecture5_grading_results"


class Status(str, Enum):
    """A student's status, as the CSV spells it; listed in the summary's order."""

    GRADED = "graded"
    PROBLEMS = "graded-with-problems"
    MISSING = "missing-notebooks"
    NOT_GRADABLE = "not-gradable"
    PENDING = "pending"

    def __str__(self) -> str:
        return self.value


class ChapterState(str, Enum):
    """What became of one chapter of a student's submission, as the state files spell it."""

    GRADED = "graded"    # autograded: score, max_score and cells are known
    MISSING = "missing"  # not submitted
    FAILED = "failed"    # submitted, but not gradable (not a notebook, the kernel died, …)

    def __str__(self) -> str:
        return self.value


@dataclass
class ChapterResult:
    """One chapter of one student: its state, its points once graded, why not otherwise.

    Stored in ``OUT/state/<student>.json`` as ``{"state": …, "score": …, "max_score": …,
    "cells": {grade id: points}, "why": …}``, with the keys that are ``None`` left out (the
    shape the grader has always written); keys this version does not know are kept.

    Examples
    --------
    >>> c = ChapterResult.from_dict({"state": "graded", "max_score": 3.0, "score": 1.0,
    ...                              "cells": {"test-return": 1.0}})
    >>> c.state is ChapterState.GRADED, c.graded, c.to_dict()["score"]
    (True, True, 1.0)
    >>> ChapterResult(ChapterState.MISSING, why="05_bellman.ipynb is missing").to_dict()
    {'state': 'missing', 'why': '05_bellman.ipynb is missing'}
    """

    state: ChapterState
    score: float | None = None
    max_score: float | None = None
    cells: dict[str, float | None] | None = None
    why: str | None = None
    #: keys of a stored chapter this version does not know, kept as they were
    extra: dict = field(default_factory=dict, repr=False)

    def __post_init__(self):
        self.state = ChapterState(self.state)

    @property
    def graded(self) -> bool:
        return self.state is ChapterState.GRADED

    def to_dict(self) -> dict:
        out = {"state": self.state.value}
        for name in ("score", "max_score", "cells", "why"):
            if getattr(self, name) is not None:
                out[name] = getattr(self, name)
        out.update(self.extra)
        return out

    @classmethod
    def from_dict(cls, data) -> "ChapterResult":
        """A stored chapter; :class:`ValueError` if it is not one (the record is then graded again)."""
        if isinstance(data, cls):
            return data
        if not isinstance(data, dict) or "state" not in data:
            raise ValueError(f"not a chapter result: {data!r}")
        names = {"state", "score", "max_score", "cells", "why"}
        return cls(**{k: v for k, v in data.items() if k in names},
                   extra={k: v for k, v in data.items() if k not in names})


_WORDS = {Status.GRADED: "graded", Status.PROBLEMS: "graded, with problems",
          Status.MISSING: "missing notebooks", Status.NOT_GRADABLE: "not gradable",
          Status.PENDING: "not graded yet"}


@dataclass
class StudentRecord:
    """One student's result: a CSV row, ``OUT/state/<student>.json``, a row of the results table.

    ``chapters`` maps a notebook stem to its :class:`ChapterResult` (dicts of the stored
    form are accepted too). ``score`` is ``None`` when the student is not gradable or
    pending, never a made-up 0.

    Examples
    --------
    >>> rec = StudentRecord("alice", Status.GRADED, 3.0, 6.0, chapters={"03_return": {"state": "graded"}})
    >>> d = rec.to_dict()
    >>> d["status"], "seconds" in d
    ('graded', False)
    >>> StudentRecord.from_dict(dict(d, future_key=1)).to_dict() == dict(d, future_key=1)
    True
    """

    student: str
    status: Status
    score: float | None = None
    max_score: float | None = None
    problems: list[str] = field(default_factory=list)
    chapters: dict[str, ChapterResult] = field(default_factory=dict)
    seconds: float | None = None
    worker: int | None = None
    fingerprint: str | None = None
    graded_at: str | None = None
    traceback: str | None = None
    #: keys of a stored record this version does not know, kept as they were
    extra: dict = field(default_factory=dict, repr=False)

    _OPTIONAL = ("seconds", "worker", "fingerprint", "graded_at", "traceback")

    def __post_init__(self):
        self.status = Status(self.status)
        if not isinstance(self.chapters, dict):
            raise ValueError(f"chapters: a dict of chapter results, not {self.chapters!r}")
        self.chapters = {stem: ChapterResult.from_dict(c) for stem, c in self.chapters.items()}

    def to_dict(self) -> dict:
        """The JSON form (the format of the state files and of the results table)."""
        out = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "extra" or (f.name in self._OPTIONAL and value is None):
                continue
            if f.name == "chapters":
                value = {stem: c.to_dict() for stem, c in value.items()}
            out[f.name] = value.value if isinstance(value, Status) else value
        out.update(self.extra)
        return out

    @classmethod
    def from_dict(cls, data: dict) -> "StudentRecord":
        names = {f.name for f in fields(cls)} - {"extra"}
        known = {k: v for k, v in data.items() if k in names}
        return cls(**known, extra={k: v for k, v in data.items() if k not in names})

    @property
    def fresh(self) -> bool:
        """Finished, by a grader that did not fail: no need to grade it again with the same files."""
        return self.status != Status.PENDING and not any(
            "internal grader error" in p for p in self.problems)


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


class StateStore:
    """``OUT/state/<student>.json``."""

    def __init__(self, out: Path):
        self.dir = Path(out) / "state"

    def get(self, student: str) -> StudentRecord | None:
        path = self.dir / f"{student}.json"
        if not path.exists():
            return None
        try:
            return StudentRecord.from_dict(json.loads(path.read_text(encoding="utf-8")))
        except (json.JSONDecodeError, TypeError, ValueError):
            return None  # unreadable: graded again

    def put(self, record: StudentRecord) -> None:
        record.graded_at = record.graded_at or time.strftime("%Y-%m-%dT%H:%M:%S%z")
        _atomic_write(self.dir / f"{record.student}.json", json.dumps(record.to_dict(), indent=1))

    def all(self) -> dict[str, StudentRecord]:
        out = {}
        for path in sorted(self.dir.glob("*.json")):
            rec = self.get(path.stem)
            if rec:
                out[rec.student] = rec
        return out


class DbStore:
    """The records in a table of the gradebook database (any SQLAlchemy URL)."""

    def __init__(self, url: str):
        import sqlalchemy as sa

        self.sa = sa
        self.engine = sa.create_engine(url, future=True)
        self.meta = sa.MetaData()
        self.table = sa.Table(
            TABLE, self.meta,
            sa.Column("student", sa.String(200), primary_key=True),
            sa.Column("record", sa.Text, nullable=False),
            sa.Column("updated_at", sa.Float, nullable=False))
        self.meta.create_all(self.engine)

    def put(self, record: StudentRecord) -> None:
        sa = self.sa
        with self.engine.begin() as conn:
            conn.execute(sa.delete(self.table).where(self.table.c.student == record.student))
            conn.execute(sa.insert(self.table).values(
                student=record.student, record=json.dumps(record.to_dict()), updated_at=time.time()))

    def all(self) -> dict[str, StudentRecord]:
        with self.engine.connect() as conn:
            rows = conn.execute(self.sa.select(self.table.c.record)).all()
        recs = [StudentRecord.from_dict(json.loads(r[0])) for r in rows]
        return {r.student: r for r in recs}

    def close(self) -> None:
        self.engine.dispose()


def pending_record(student: str, why: str) -> StudentRecord:
    return StudentRecord(student, Status.PENDING, problems=[why])


def _points(value) -> str:
    return "" if value is None else f"{value:g}"


def write_csv(path: Path, records: list[StudentRecord], chapters: list[str]) -> None:
    """One row per record: student, status, score, max_score, problems, then points per chapter.

    A chapter that was not graded (missing, not a notebook, kernel died) has an empty
    cell, never a 0; a student whose status is ``not-gradable`` or ``pending`` has an
    empty ``score``.
    """
    rows = []
    for rec in sorted(records, key=lambda r: r.student):
        row = {"student": rec.student, "status": rec.status.value, "score": _points(rec.score),
               "max_score": _points(rec.max_score), "problems": "; ".join(rec.problems)}
        for stem in chapters:
            c = rec.chapters.get(stem)
            row[stem] = _points(c.score) if c and c.graded else ""
        rows.append(row)
    fd, tmp = tempfile.mkstemp(dir=Path(path).parent, suffix=".csv.tmp")
    with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=CSV_FIELDS + chapters)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(tmp, path)


def summary(records: list[StudentRecord]) -> str:
    """Counts per status, then one line per student with problems, naming them."""
    counts = {s: sum(r.status == s for r in records) for s in Status}
    parts = [f"{counts[s]} {_WORDS[s]}" for s in Status if counts[s]]
    lines = [f"{len(records)} students: " + (", ".join(parts) if parts else "none")]
    flagged = [r for r in sorted(records, key=lambda r: r.student) if r.status != Status.GRADED]
    if flagged:
        lines.append("Problems:")
        for rec in flagged:
            lines.append(f"  {rec.student} [{rec.status.value}]: " + "; ".join(rec.problems))
    return "\n".join(lines)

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
from pathlib import Path

from .worker import GRADED, MISSING, NOT_GRADABLE, PENDING, PROBLEMS, STATUS_ORDER

__all__ = ["StateStore", "DbStore", "write_csv", "summary", "pending_record", "CSV_FIELDS"]

CSV_FIELDS = ["student", "status", "score", "max_score", "problems"]
TABLE = "lecture5_grading_results"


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

    def get(self, student: str) -> dict | None:
        path = self.dir / f"{student}.json"
        if not path.exists():
            return None
        try:
            return json.loads(path.read_text(encoding="utf-8"))
        except json.JSONDecodeError:
            return None

    def put(self, record: dict) -> None:
        record = dict(record, graded_at=record.get("graded_at") or time.strftime("%Y-%m-%dT%H:%M:%S%z"))
        _atomic_write(self.dir / f"{record['student']}.json", json.dumps(record, indent=1))

    def all(self) -> dict[str, dict]:
        out = {}
        for path in sorted(self.dir.glob("*.json")):
            rec = self.get(path.stem)
            if rec:
                out[rec["student"]] = rec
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

    def put(self, record: dict) -> None:
        sa = self.sa
        with self.engine.begin() as conn:
            conn.execute(sa.delete(self.table).where(self.table.c.student == record["student"]))
            conn.execute(sa.insert(self.table).values(
                student=record["student"], record=json.dumps(record), updated_at=time.time()))

    def all(self) -> dict[str, dict]:
        with self.engine.connect() as conn:
            rows = conn.execute(self.sa.select(self.table.c.record)).all()
        recs = [json.loads(r[0]) for r in rows]
        return {r["student"]: r for r in recs}

    def close(self) -> None:
        self.engine.dispose()


def pending_record(student: str, why: str) -> dict:
    return {"student": student, "status": PENDING, "score": None, "max_score": None,
            "problems": [why], "chapters": {}}


def write_csv(path: Path, records: list[dict], chapters: list[str]) -> None:
    """One row per record: student, status, score, max_score, problems, then points per chapter.

    A chapter that was not graded (missing, not a notebook, kernel died) has an empty
    cell, never a 0; a student whose status is ``not-gradable`` or ``pending`` has an
    empty ``score``.
    """
    fields = CSV_FIELDS + chapters
    rows = []
    for rec in sorted(records, key=lambda r: r["student"]):
        row = {"student": rec["student"], "status": rec["status"],
               "score": "" if rec.get("score") is None else f"{rec['score']:g}",
               "max_score": "" if rec.get("max_score") is None else f"{rec['max_score']:g}",
               "problems": "; ".join(rec.get("problems", []))}
        for stem in chapters:
            c = rec.get("chapters", {}).get(stem)
            row[stem] = f"{c['score']:g}" if c and c.get("state") == "graded" else ""
        rows.append(row)
    fd, tmp = tempfile.mkstemp(dir=Path(path).parent, suffix=".csv.tmp")
    with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(tmp, path)


def summary(records: list[dict]) -> str:
    """Counts per status, then one line per student with problems, naming them."""
    counts = {s: 0 for s in STATUS_ORDER}
    for rec in records:
        counts[rec["status"]] = counts.get(rec["status"], 0) + 1
    words = {GRADED: "graded", PROBLEMS: "graded, with problems", MISSING: "missing notebooks",
             NOT_GRADABLE: "not gradable", PENDING: "not graded yet"}
    parts = [f"{counts[s]} {words[s]}" for s in STATUS_ORDER if counts.get(s)]
    lines = [f"{len(records)} students: " + (", ".join(parts) if parts else "none")]
    flagged = [r for r in sorted(records, key=lambda r: r["student"]) if r["status"] != GRADED]
    if flagged:
        lines.append("Problems:")
        for rec in flagged:
            lines.append(f"  {rec['student']} [{rec['status']}]: " + "; ".join(rec.get("problems", [])))
    return "\n".join(lines)

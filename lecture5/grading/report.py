"""What a run hands the TA: ``OUT/grades.csv`` with a row for every student, the summary,
and with ``--lms`` the LMS's import file (:mod:`lecture5.grading.lms`)."""

from __future__ import annotations

import sys

from . import intake, lms, logins, similarity
from .plan import Run
from .results import DbStore, StateStore, StudentRecord, pending_record, summary, write_csv

__all__ = ["report", "export_only", "write_lms", "EXIT_INTERRUPTED"]

#: The exit code of an interrupted run (the shell's 128 + SIGINT).
EXIT_INTERRUPTED = 130


def report(run: Run, batch: dict, records: dict[str, StudentRecord], interrupted: bool) -> int:
    """grades.csv with a row for every student in the batch, the summary; the exit code."""
    out = run.out
    for student in batch:
        records.setdefault(student, pending_record(
            student, "not graded yet (the run was interrupted; rerun to resume)"))
    rows = [records[s] for s in sorted(batch)]
    # OUT/similarity.csv and .html; similar answers named in problems, scores untouched
    similarity.flag(rows, similarity.for_batch(out, batch, run.tmpl, getattr(run.args, "similarity_threshold", None)))
    # two students whose notebooks carry the same personal numbers: both named, scores untouched
    similarity.flag(rows, logins.for_batch(batch, run.tmpl))
    write_csv(out / "grades.csv", rows, run.chapters)
    text = summary(rows)
    (out / "summary.txt").write_text(text + "\n", encoding="utf-8")
    print(text)
    print(f"grades: {out / 'grades.csv'}   feedback: {out / 'feedback'}/<student>/")
    write_lms(run, rows)
    if interrupted:
        print("interrupted: finished students are kept; run the same command again to resume",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    return 0


def export_only(run: Run) -> int:
    """``--export-only``: grades.csv from the records (every shard's, with ``--db``), no grading."""
    args, out = run.args, run.out
    records = DbStore(args.db).all() if args.db else StateStore(out).all()
    if args.submissions is not None:
        batch, _ = intake.gather(args.submissions, args.regexp, run.notebooks)
        for student in batch:
            records.setdefault(student, pending_record(student, "no record: not graded by any shard yet"))
    write_csv(out / "grades.csv", list(records.values()), run.chapters)
    print(summary(list(records.values())))
    print(f"grades: {out / 'grades.csv'}")
    write_lms(run, list(records.values()))
    return 0


def write_lms(run: Run, rows: list[StudentRecord]) -> None:
    """With ``--lms``: ``OUT/lms-<lms>.csv`` from the roster, and its lists (printed, and in
    ``OUT/lms-<lms>.txt``)."""
    if not run.args.lms:
        return
    result = lms.fill(run.roster, rows, run.args.lms_column, run.args.roster_key)
    dest = run.out / lms.LMS[run.args.lms]["file"]
    lms.write(result, dest, run.roster)
    text = lms.report(result, dest)
    dest.with_suffix(".txt").write_text(text + "\n", encoding="utf-8")
    print(text)
    print(f"{run.args.lms} import file: {dest}")

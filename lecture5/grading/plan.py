"""One run's plan: whose submissions, which of them to grade, which records still stand.

:class:`Run` is one invocation of ``lecture5-grade``: its options, folders and settings.
:func:`gather` reads SUBMISSIONS and keeps this shard's students; :func:`plan` keeps an
untouched copy of every student's files and decides who is graded: a student whose
record carries the same fingerprint (same files, same masters and course code, same
grading settings) keeps it, unless ``--force`` or ``--regrade`` says otherwise.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
from dataclasses import dataclass
from pathlib import Path

from ..notebook import ASSIGNMENT, load
from . import intake
from .results import StateStore, StudentRecord
from .settings import GradingSettings
from .shard import shard_of

__all__ = ["Run", "gather", "plan", "fingerprint"]


@dataclass
class Run:
    """One invocation: its options, folders and grading settings."""

    args: argparse.Namespace
    settings: GradingSettings
    course: Path
    chapters: list[str]
    tmpl: Path | None = None  # OUT/course, once built
    mhash: str = ""           # of the masters, the course config and lecture5 (build.course_hash)
    roster: object = None     # lms.Roster with --lms

    @property
    def out(self) -> Path:
        return self.settings.out

    @property
    def notebooks(self) -> list[str]:
        return [f"{c}.ipynb" for c in self.chapters]


def gather(run: Run) -> dict[str, intake.Submission]:
    """SUBMISSIONS read, warnings printed, only this shard's students kept."""
    args = run.args
    batch, warnings = intake.gather(args.submissions, args.regexp, run.notebooks)
    for w in warnings:
        print(f"warning: {w}", file=sys.stderr)
    if args.shard:
        k, n = args.shard
        batch = {s: sub for s, sub in batch.items() if shard_of(s, n) == k}
    if not batch:
        print("lecture5-grade: no submissions found", file=sys.stderr)
    return batch


def fingerprint(files_hash: str, grading_hash: str) -> str:
    """A student's fingerprint: their files' hash with the run's grading hash.

    Examples
    --------
    >>> fingerprint("a", "b") == fingerprint("a", "b") != fingerprint("a", "c")
    True
    """
    return hashlib.sha256((files_hash + grading_hash).encode()).hexdigest()


def plan(run: Run, batch: dict, store: StateStore) -> tuple[list, dict[str, StudentRecord]]:
    """Keep every original; ``(todo, kept)``: the students to grade, the records still good.

    ``todo`` holds ``(student, NotebookPlan, fingerprint)`` tasks for the workers.
    """
    args = run.args
    released = {p.stem: load(p) for p in sorted((run.tmpl / "release" / ASSIGNMENT).glob("*.ipynb"))}
    grading_hash = run.settings.grading_hash(run.mhash)
    todo, records = [], {}
    for student, sub in sorted(batch.items()):
        intake.keep_original(sub, run.out / "originals")
        fp = fingerprint(sub.fingerprint(), grading_hash)
        old = store.get(student)
        if old and old.fingerprint == fp and old.fresh \
                and not args.force and student not in args.regrade:
            records[student] = old
            continue
        todo.append((student, intake.plan_student(sub, released), fp))
    unknown = sorted(set(args.regrade) - set(batch))
    if unknown:
        print(f"warning: --regrade {', '.join(unknown)}: not in SUBMISSIONS", file=sys.stderr)
    if records:
        print(f"{len(records)} students already graded with these files and masters: kept")
    return todo, records

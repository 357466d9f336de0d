"""``lecture5-grade SUBMISSIONS --out OUT``: a batch of submissions to scores, feedback and a CSV.

See docs/ta-guide.md for the TA's walk-through and the trust model. In short:

1. read SUBMISSIONS (folder per student, loose ``<student>_<NN_name>.ipynb`` files, or an
   LMS zip), keep an untouched read-only copy of every student's files in
   ``OUT/originals/`` (:mod:`~lecture5.grading.intake`, :mod:`~lecture5.grading.plan`);
2. build the nbgrader course in ``OUT/course`` from the masters (``generate_assignment``),
   one worker course per worker in ``OUT/work/w<k>`` (removed at the end of the run;
   :mod:`~lecture5.grading.build`); OUT is 0700 and nothing in it is readable by other users;
3. probe the sandbox (bubblewrap + prlimit); refuse if it cannot start (:mod:`~lecture5.grading.probe`);
4. grade students in parallel, one student per worker at a time, one sandboxed kernel per
   notebook (:mod:`~lecture5.grading.batch`, :mod:`~lecture5.grading.worker`); each finished
   student is recorded at once in ``OUT/state/`` (so an interrupted run resumes), feedback
   goes to ``OUT/feedback/<student>/``;
5. write ``OUT/grades.csv`` (one row per student, always) and print a summary;
6. with ``--lms canvas|moodle --roster EXPORT.csv``, also ``OUT/lms-<lms>.csv``: the LMS's own
   roster export with this assignment's scores filled in (:mod:`~lecture5.grading.report`,
   :mod:`~lecture5.grading.lms`).
"""

from __future__ import annotations

import argparse
import faulthandler
import os
import signal
import stat
import sys
from pathlib import Path

from ..course import COURSE
from . import build, intake, lms, plan, probe, report
from .environment import install_command, missing_modules, readable_bytecode
from .locks import RunLock
from .results import DbStore, StateStore
from .settings import GradingSettings, format_size, normalize_db_url, parse_size
from .shard import parse_shard, shard_from_env
from .similarity import DEFAULT_THRESHOLD, parse_threshold

__all__ = ["main", "parse_args", "EXIT_REFUSED", "EXIT_MISSING_MODULES"]

#: Exit codes besides 0 (done), 1 (SUBMISSIONS unreadable), 2 (bad options) and 130 (interrupted).
EXIT_REFUSED = 3          # no sandbox: student code would run unprotected
EXIT_MISSING_MODULES = 4  # a Python module the grader needs is not installed

_DEFAULT = GradingSettings()


def parse_args(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="lecture5-grade",
        description="Grade a batch of Lecture 5 submissions: scores, feedback and OUT/grades.csv.",
        epilog="The TA guide: docs/ta-guide.md")
    add = p.add_argument
    add("submissions", nargs="?", type=Path,
        help="folder (one subfolder per student, or <student>_<NN_name>.ipynb files) or LMS zip")
    add("--out", type=Path, required=True, help="output folder (state, feedback, grades.csv)")
    add("--workers", type=int, default=max(1, min(os.cpu_count() or 1, 8)),
        help="students graded at once (default: the number of cores, at most 8)")
    add("--db", metavar="URL", help="gradebook SQLAlchemy URL, e.g. "
        "postgresql://user@host/lecture5 (default: one SQLite gradebook per worker in OUT)")
    add("--shard", type=parse_shard, metavar="K/N", help="grade only share K of N (several machines); "
        "auto: K and N from a Slurm job array, auto/N: K from a Kubernetes Indexed Job")
    add("--course", type=Path, help="nbgrader course folder with nbgrader_config.py and "
        "source/lecture5/ (default: the repository's autograder/)")
    add("--timeout", type=int, default=_DEFAULT.timeout,
        help="seconds per cell (default: the course's Execute.timeout)")
    add("--notebook-budget", type=int, default=_DEFAULT.notebook_budget,
        help=f"seconds per notebook in total (default {_DEFAULT.notebook_budget})")
    add("--memory", type=parse_size, default=_DEFAULT.memory_bytes,
        help=f"memory cap per kernel (default {format_size(_DEFAULT.memory_bytes)})")
    add("--nproc", type=int, default=_DEFAULT.nproc,
        help=f"process/thread cap per kernel (default {_DEFAULT.nproc})")
    add("--max-output", type=parse_size, default=_DEFAULT.max_output_bytes,
        help=f"output bytes kept per cell (figures count too; default {format_size(_DEFAULT.max_output_bytes)})")
    add("--regexp", default=intake.DEFAULT_REGEXP,
        help="named regexp (student_id, file_id) for loose files and zip entries")
    add("--regrade", action="append", default=[], metavar="STUDENT",
        help="grade this student again even if finished (repeatable)")
    add("--force", action="store_true", help="grade everyone again")
    add("--no-sandbox", action="store_true", help="run student code without the sandbox (trusted submissions only)")
    add("--export-only", action="store_true",
        help="grade nothing; write OUT/grades.csv from the records (all shards with --db)")
    add("--no-progress", action="store_true", help="no progress bar")
    add("--lms", choices=sorted(lms.LMS), help="also write OUT/lms-<lms>.csv, an import file for that LMS "
        "(needs --roster)")
    add("--roster", type=Path, metavar="EXPORT.csv",
        help="the LMS's own gradebook export: the template of OUT/lms-<lms>.csv")
    add("--lms-column", metavar="NAME", help="the roster column for the score (default: the first "
        "column starting with 'Lecture 5', else a new column 'Lecture 5')")
    add("--roster-key", metavar="COLUMN", help="match student ids with this roster column only "
        "(default: Canvas SIS Login ID, SIS User ID; Moodle Username, Email address, ID number)")
    p.add_argument("--similarity-threshold", type=parse_threshold, metavar="SCORE", help="name pairs of answers "
                   f"this similar in both students' problems (default {DEFAULT_THRESHOLD}; off: nobody; "
                   "OUT/similarity.html)")
    args = p.parse_args(argv)
    _check_args(p, args)
    return args


def _check_args(p: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """The rules between options; ``--shard auto`` resolved from the scheduler."""
    if not args.export_only and args.submissions is None:
        p.error("SUBMISSIONS is required (unless --export-only)")
    if args.shard and not args.db:
        p.error("--shard needs --db: the shards must share one gradebook (PostgreSQL)")
    if args.shard and args.shard[0] == "auto":
        try:
            args.shard = shard_from_env(args.shard[1])
        except ValueError as exc:
            p.error(str(exc))
    if args.lms and not args.roster:
        p.error(f"--lms {args.lms} needs --roster: the gradebook CSV exported from {args.lms}")
    if (args.roster or args.lms_column or args.roster_key) and not args.lms:
        p.error("--roster, --lms-column and --roster-key need --lms canvas or --lms moodle")
    if args.workers < 1:
        p.error("--workers must be at least 1")


def main(argv=None) -> int:
    faulthandler.register(signal.SIGUSR1)  # `kill -USR1 <pid>` prints where a run is stuck
    args = parse_args(argv)
    missing = missing_modules(args.db)
    if missing:
        print(f"lecture5-grade: missing Python modules: {', '.join(missing)}; "
              f"install them with: {install_command(missing)}", file=sys.stderr)
        return EXIT_MISSING_MODULES
    bin_dir = str(Path(sys.executable).parent)
    os.environ["PATH"] = bin_dir + os.pathsep + os.environ.get("PATH", "")  # nbgrader runs alembic
    out = args.out.resolve()
    readable_bytecode()   # before the umask: what a kernel imports must be readable by the sandbox's uid
    umask = os.umask(0o077)  # nothing the grader writes is for other users: OUT holds the masters
    try:
        out.mkdir(parents=True, exist_ok=True, mode=0o700)
        _private(out)
        with RunLock(out / ".lock"):
            try:
                return _grade(args, GradingSettings.from_args(args, out, bin_dir))
            except intake.IntakeError as exc:
                print(f"lecture5-grade: {exc}", file=sys.stderr)
                return 1
            finally:
                _private(out)  # copies (shutil.copy) keep their source's mode: once more at the end
    finally:
        os.umask(umask)


def _grade(args: argparse.Namespace, settings: GradingSettings) -> int:
    """The run, once the options are checked and OUT is locked: its exit code."""
    args.db = normalize_db_url(args.db)
    course = (args.course or COURSE).resolve()
    run = plan.Run(args, settings, course, [m.stem for m in build.masters(course)])
    if args.lms:  # read the roster before grading anything: a wrong file stops the run at once
        try:
            run.roster = lms.Roster.read(args.roster, args.lms)
            run.roster.key_columns(args.roster_key)
        except lms.RosterError as exc:
            print(f"lecture5-grade: {exc}", file=sys.stderr)
            return 2
    if args.export_only:
        return report.export_only(run)
    batch = plan.gather(run)
    run.tmpl, run.mhash = build.build_course(course, settings.out, args.db, settings)
    if settings.sandbox and not probe.prepare(settings, course, args.submissions):
        return EXIT_REFUSED
    store = StateStore(settings.out)
    dbstore = DbStore(args.db) if args.db else None
    todo, records = plan.plan(run, batch, store)
    interrupted = False
    if todo:
        # only here: the pool imports the worker, hence nbgrader and tqdm, which
        # missing_modules() has just found (an import at the top would fail before it could say so)
        from .batch import grade_all

        try:
            grade_all(run, todo, store, dbstore, records)
        except KeyboardInterrupt:
            interrupted = True
    if dbstore:
        dbstore.close()
    return report.report(run, batch, records, interrupted)


def _private(out: Path) -> None:
    """OUT 0700, and nothing in it readable by others (an OUT of an earlier version was 0755/0644)."""
    os.chmod(out, 0o700)
    for folder, dirs, files in os.walk(out):
        for name in dirs + files:
            path = os.path.join(folder, name)
            mode = os.lstat(path).st_mode
            if not stat.S_ISLNK(mode) and mode & 0o077:
                os.chmod(path, stat.S_IMODE(mode) & ~0o077)


if __name__ == "__main__":
    sys.exit(main())

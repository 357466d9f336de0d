"""``lecture5-grade SUBMISSIONS --out OUT``: a batch of submissions to scores, feedback and a CSV.

See docs/ta-guide.md for the TA's walk-through and the trust model. In short:

1. read SUBMISSIONS (folder per student, loose ``<student>_<NN_name>.ipynb`` files, or an
   LMS zip), keep an untouched read-only copy of every student's files in
   ``OUT/originals/``;
2. build the nbgrader course in ``OUT/course`` from the masters (``generate_assignment``),
   one worker course per worker in ``OUT/work/w<k>`` (removed at the end of the run);
   OUT is 0700 and nothing in it is readable by other users;
3. probe the sandbox (bubblewrap + prlimit); refuse if it cannot start;
4. grade students in parallel, one student per worker at a time, one sandboxed kernel per
   notebook; each finished student is recorded at once in ``OUT/state/`` (so an
   interrupted run resumes), feedback goes to ``OUT/feedback/<student>/``;
5. write ``OUT/grades.csv`` (one row per student, always) and print a summary;
6. with ``--lms canvas|moodle --roster EXPORT.csv``, also ``OUT/lms-<lms>.csv``: the LMS's own
   roster export with this assignment's scores filled in (:mod:`lecture5.grading.lms`).
"""

from __future__ import annotations

import argparse
import fcntl
import hashlib
import json
import os
import queue
import shutil
import stat
import sys
from dataclasses import dataclass
from pathlib import Path

from ..notebook import ASSIGNMENT, load
from . import intake
from .results import DbStore, StateStore, Status, StudentRecord, pending_record, summary, write_csv

__all__ = ["main", "parse_args", "shard_of", "shard_from_env", "missing_modules", "EXIT_REFUSED",
           "EXIT_MISSING_MODULES"]

GRADER_VERSION = "1"
_LMS_NAMES = ("canvas", "moodle")  # lecture5.grading.lms.LMS, without importing it for --help

#: Exit codes besides 0 (done), 1 (SUBMISSIONS unreadable), 2 (bad options) and 130 (interrupted).
EXIT_REFUSED = 3          # no sandbox: student code would run unprotected
EXIT_MISSING_MODULES = 4  # a Python module the grader needs is not installed

#: What the grader and its workers import, all brought by the ``course`` extra.
NEEDED_MODULES = ("nbgrader", "nbconvert", "nbclient", "nbformat", "traitlets", "jupyter_client",
                  "ipykernel", "sqlalchemy", "tqdm", "copydetect")


def _default_course() -> Path:
    from lecture5.course import COURSE

    return COURSE


def _size(text: str) -> int:
    units = {"k": 1024, "m": 1024**2, "g": 1024**3}
    text = text.strip().lower().rstrip("ib")
    if text and text[-1] in units:
        return int(float(text[:-1]) * units[text[-1]])
    return int(text)


def _shard(text: str):
    """``K/N``, or ``auto`` / ``auto/N`` (resolved from the scheduler by :func:`shard_from_env`)."""
    if text == "auto" or text.startswith("auto/"):
        n = text[5:]
        if n and not (n.isdigit() and int(n) >= 1):
            raise argparse.ArgumentTypeError(f"--shard {text}: N must be a whole number of shards, 1 or more")
        return ("auto", int(n) if n else None)
    try:
        k, n = (int(x) for x in text.split("/"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--shard wants K/N (for example 1/3), auto or auto/N, not {text!r}")
    if not 1 <= k <= n:
        raise argparse.ArgumentTypeError(f"--shard {text}: K must be between 1 and N")
    return k, n


def shard_from_env(n: int | None, env=None) -> tuple[int, int]:
    """``(K, N)`` of ``--shard auto`` from the scheduler's environment; ``ValueError`` if it says none.

    * a Slurm job array: ``SLURM_ARRAY_TASK_ID`` and ``SLURM_ARRAY_TASK_COUNT`` (with
      ``SLURM_ARRAY_TASK_MIN`` and ``_STEP``, so ``--array=0-3`` and ``--array=1-4`` both give
      shards 1..4); an N given as ``auto/N`` must agree;
    * a Kubernetes Indexed Job: ``JOB_COMPLETION_INDEX`` (0-based) with N from ``auto/N``
      (the Job's ``completions``).

    Examples
    --------
    >>> shard_from_env(None, {"SLURM_ARRAY_TASK_ID": "0", "SLURM_ARRAY_TASK_COUNT": "4",
    ...                       "SLURM_ARRAY_TASK_MIN": "0"})
    (1, 4)
    >>> shard_from_env(3, {"JOB_COMPLETION_INDEX": "2"})
    (3, 3)
    """
    env = os.environ if env is None else env

    def number(name, default=None):
        value = env.get(name, default)
        try:
            return int(value)
        except (TypeError, ValueError):
            raise ValueError(f"--shard auto: {name}={value!r} is not a whole number") from None

    if env.get("SLURM_ARRAY_TASK_ID") not in (None, ""):
        if env.get("SLURM_ARRAY_TASK_COUNT") in (None, ""):
            raise ValueError("--shard auto: SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is "
                             "not; run inside an sbatch --array job, or give --shard K/N")
        task, count = number("SLURM_ARRAY_TASK_ID"), number("SLURM_ARRAY_TASK_COUNT")
        first, step = number("SLURM_ARRAY_TASK_MIN", task if count == 1 else 0), \
            number("SLURM_ARRAY_TASK_STEP", 1)
        offset, rest = divmod(task - first, step or 1)
        k = offset + 1
        if rest or not 1 <= k <= count:
            raise ValueError(f"--shard auto: Slurm task {task} is not one of {count} tasks from "
                             f"{first} in steps of {step}; give --shard K/N")
        if n is not None and n != count:
            raise ValueError(f"--shard auto/{n}: the Slurm array has {count} tasks, not {n}")
        return k, count
    if env.get("JOB_COMPLETION_INDEX") not in (None, ""):
        index = number("JOB_COMPLETION_INDEX")
        if n is None:
            raise ValueError("--shard auto: JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job) but "
                             "it does not say how many shards there are: give --shard auto/N with the "
                             "Job's completions as N")
        if not 0 <= index < n:
            raise ValueError(f"--shard auto/{n}: JOB_COMPLETION_INDEX={index} must be between 0 and {n - 1}")
        return index + 1, n
    raise ValueError("--shard auto: neither SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT (a Slurm "
                     "job array) nor JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is set; "
                     "give --shard K/N")


def shard_of(student: str, n: int) -> int:
    """The shard (1..n) a student belongs to: a stable hash, the same on every machine.

    Examples
    --------
    >>> [shard_of(s, 2) for s in ("alice", "bob", "carol")]
    [1, 2, 2]
    >>> shard_of("alice", 1)
    1
    """
    return int(hashlib.sha256(student.encode()).hexdigest(), 16) % n + 1


def parse_args(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="lecture5-grade",
        description="Grade a batch of Lecture 5 submissions: scores, feedback and OUT/grades.csv.",
        epilog="The TA guide: docs/ta-guide.md")
    p.add_argument("submissions", nargs="?", type=Path,
                   help="folder (one subfolder per student, or <student>_<NN_name>.ipynb files) or LMS zip")
    p.add_argument("--out", type=Path, required=True, help="output folder (state, feedback, grades.csv)")
    p.add_argument("--workers", type=int, default=max(1, min(os.cpu_count() or 1, 8)),
                   help="students graded at once (default: the number of cores, at most 8)")
    p.add_argument("--db", metavar="URL", help="gradebook SQLAlchemy URL, e.g. "
                   "postgresql://user@host/lecture5 (default: one SQLite gradebook per worker in OUT)")
    p.add_argument("--shard", type=_shard, metavar="K/N", help="grade only share K of N (several machines); "
                   "auto: K and N from a Slurm job array, auto/N: K from a Kubernetes Indexed Job")
    p.add_argument("--course", type=Path, help="nbgrader course folder with nbgrader_config.py and "
                   "source/lecture5/ (default: the repository's autograder/)")
    p.add_argument("--timeout", type=int, help="seconds per cell (default: the course's Execute.timeout)")
    p.add_argument("--notebook-budget", type=int, default=300, help="seconds per notebook in total")
    p.add_argument("--memory", default="2G", help="memory cap per kernel (default 2G)")
    p.add_argument("--nproc", type=int, default=128, help="process/thread cap per kernel")
    p.add_argument("--max-output", type=_size, default="2M",
                   help="output bytes kept per cell (figures count too; default 2M)")
    p.add_argument("--regexp", default=intake.DEFAULT_REGEXP,
                   help="named regexp (student_id, file_id) for loose files and zip entries")
    p.add_argument("--regrade", action="append", default=[], metavar="STUDENT",
                   help="grade this student again even if finished (repeatable)")
    p.add_argument("--force", action="store_true", help="grade everyone again")
    p.add_argument("--no-sandbox", action="store_true",
                   help="run student code without the sandbox (trusted submissions only)")
    p.add_argument("--export-only", action="store_true",
                   help="grade nothing; write OUT/grades.csv from the records (all shards with --db)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--lms", choices=sorted(_LMS_NAMES),
                   help="also write OUT/lms-<lms>.csv, an import file for that LMS (needs --roster)")
    p.add_argument("--roster", type=Path, metavar="EXPORT.csv",
                   help="the LMS's own gradebook export: the template of OUT/lms-<lms>.csv")
    p.add_argument("--lms-column", metavar="NAME", help="the roster column for the score (default: the first "
                   "column starting with 'Lecture 5', else a new column 'Lecture 5')")
    p.add_argument("--roster-key", metavar="COLUMN", help="match student ids with this roster column only "
                   "(default: Canvas SIS Login ID, SIS User ID; Moodle Username, Email address, ID number)")
    from .similarity import DEFAULT_THRESHOLD, parse_threshold
    p.add_argument("--similarity-threshold", type=parse_threshold, metavar="SCORE", help="name pairs of answers "
                   f"this similar in both students' problems (default {DEFAULT_THRESHOLD}; off: nobody; OUT/similarity.html)")
    args = p.parse_args(argv)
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
    return args


def _hash_files(paths) -> str:
    h = hashlib.sha256()
    for path in paths:
        h.update(path.name.encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


class _Lock:
    def __init__(self, path: Path):
        path.parent.mkdir(parents=True, exist_ok=True)
        self.fh = open(path, "w")

    def __enter__(self):
        try:
            fcntl.flock(self.fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise SystemExit(f"lecture5-grade: another run is using {self.fh.name}; wait for it")
        return self

    def __exit__(self, *exc):
        fcntl.flock(self.fh, fcntl.LOCK_UN)
        self.fh.close()


class _DbSetupLock:
    """Serialize course set-up across processes/machines sharing one PostgreSQL gradebook."""

    def __init__(self, url: str | None):
        self.url = url if url and url.startswith("postgresql") else None

    def __enter__(self):
        if self.url:
            import sqlalchemy as sa

            self.engine = sa.create_engine(self.url)
            self.conn = self.engine.connect()
            self.conn.execute(sa.text("SELECT pg_advisory_lock(550501)"))
        return self

    def __exit__(self, *exc):
        if self.url:
            import sqlalchemy as sa

            self.conn.execute(sa.text("SELECT pg_advisory_unlock(550501)"))
            self.conn.close()
            self.engine.dispose()


def _build_course(course: Path, out: Path, db_url: str | None, settings: dict) -> tuple[Path, str]:
    """OUT/course: the masters and their release, the gradebook knows the assignment."""
    from . import pipeline

    masters = sorted((course / "source" / ASSIGNMENT).glob("[0-9][0-9]_*.ipynb"))
    if not masters:
        raise SystemExit(f"lecture5-grade: no masters in {course / 'source' / ASSIGNMENT}")
    config_path = course / "nbgrader_config.py"
    # the masters, the course config and all of lecture5 (pipeline, guard, self-checks, library):
    # a change to any of them can change a grade, so it grades everyone again
    package = sorted(Path(pipeline.__file__).resolve().parent.parent.rglob("*.py"))
    mhash = _hash_files(masters + ([config_path] if config_path.exists() else []) + package)
    tmpl = out / "course"
    stamp = tmpl / ".masters-sha256"
    db = db_url or "sqlite:///" + str((tmpl / "gradebook.db").resolve())
    if stamp.exists() and stamp.read_text() == mhash and (tmpl / "release" / ASSIGNMENT).exists() \
            and not db_url:
        return tmpl, mhash
    with _DbSetupLock(db_url):
        if tmpl.exists():
            shutil.rmtree(tmpl)
        src = tmpl / "source" / ASSIGNMENT
        src.mkdir(parents=True)
        for m in masters:
            shutil.copy(m, src / m.name)
        _generate_assignment(config_path, tmpl, db, settings)
        if db_url:
            DbStore(db_url).close()  # create the results table once, under the lock
    stamp.write_text(mhash)
    return tmpl, mhash


def _generate_assignment(config_path: Path, root: Path, db: str, settings: dict) -> None:
    from nbgrader.converters import GenerateAssignment
    from nbgrader.coursedir import CourseDirectory

    from .pipeline import PipelineError
    from .worker import nbgrader_config

    try:
        c = nbgrader_config(config_path, root, db, settings)
    except PipelineError as exc:
        raise SystemExit(f"lecture5-grade: {exc}")
    app = GenerateAssignment(coursedir=CourseDirectory(config=c), config=c)
    app.force = True
    app.create_assignment = True
    try:
        app.start()
    except Exception as exc:  # noqa: BLE001
        raise SystemExit(f"lecture5-grade: nbgrader generate_assignment failed: {exc}")


def _worker_course(tmpl: Path, out: Path, k: int, mhash: str, db_url: str | None) -> tuple[Path, str]:
    root = out / "work" / f"w{k}"
    stamp = root / ".masters-sha256"
    if not (stamp.exists() and stamp.read_text() == mhash):
        if root.exists():
            shutil.rmtree(root)
        root.mkdir(parents=True)
        for step in ("source", "release"):
            shutil.copytree(tmpl / step, root / step)
        if not db_url:
            shutil.copy(tmpl / "gradebook.db", root / "gradebook.db")
        stamp.write_text(mhash)
    return root, db_url or "sqlite:///" + str((root / "gradebook.db").resolve())


def _protected_paths(course: Path, out: Path, submissions: Path | None) -> list[str]:
    """The grader's folders: OUT, the course, the repository checkout, the submissions, home.

    The sandbox binds no read-only path that is or holds one of them (only the folders
    inside them the kernel's Python needs: a venv in the checkout, an interpreter in
    home), and the probe checks that the kernel sees nothing else of them
    (see sandbox.mount_plan and sandbox.probe).
    """
    import lecture5

    pkg = Path(lecture5.__file__).resolve().parent
    protected = {out.resolve(), course.resolve()}
    repo = pkg.parent
    if (repo / ".git").exists() or (repo / "autograder").exists():
        protected.add(repo)
    if submissions is not None:
        s = submissions.resolve()
        protected.add(s if s.is_dir() else s.parent)
    protected.add(Path.home().resolve())
    protected.discard(Path("/"))
    return sorted(str(p) for p in protected)


def missing_modules(db_url: str | None = None) -> list[str]:
    """The modules the grader needs that cannot be imported here (cheap: nothing is imported).

    Examples
    --------
    >>> missing_modules()
    []
    """
    import importlib.util

    def absent(name: str) -> bool:
        try:
            return importlib.util.find_spec(name) is None
        except (ImportError, ValueError):
            return True

    missing = [m for m in NEEDED_MODULES if absent(m)]
    if db_url and db_url.startswith("postgres") and absent("psycopg") and absent("psycopg2"):
        missing.append("psycopg2")
    return missing


def _install_command(missing: list[str]) -> str:
    """The pip command that brings ``missing``: the course extra from this checkout, with its pins."""
    repo = Path(__file__).resolve().parents[2]
    parts = [sys.executable, "-m", "pip", "install"]
    if set(missing) - {"psycopg2"}:
        if (repo / "pyproject.toml").exists():
            if (repo / "constraints.txt").exists():
                parts += ["-c", str(repo / "constraints.txt")]
            parts += ["-e", f"'{repo}[course]'"]
        else:
            parts.append("'lecture5[course]'")
    if "psycopg2" in missing:
        parts.append("psycopg2-binary")
    return " ".join(parts)


def main(argv=None) -> int:
    import faulthandler
    import signal

    faulthandler.register(signal.SIGUSR1)  # `kill -USR1 <pid>` prints where a run is stuck
    args = parse_args(argv)
    missing = missing_modules(args.db)
    if missing:
        print(f"lecture5-grade: missing Python modules: {', '.join(missing)}; "
              f"install them with: {_install_command(missing)}", file=sys.stderr)
        return EXIT_MISSING_MODULES
    bin_dir = str(Path(sys.executable).parent)
    os.environ["PATH"] = bin_dir + os.pathsep + os.environ.get("PATH", "")  # nbgrader runs alembic
    out = args.out.resolve()
    umask = os.umask(0o077)  # nothing the grader writes is for other users: OUT holds the masters
    try:
        out.mkdir(parents=True, exist_ok=True, mode=0o700)
        _private(out)
        with _Lock(out / ".lock"):
            try:
                return _main(args, out, bin_dir)
            except intake.IntakeError as exc:
                print(f"lecture5-grade: {exc}", file=sys.stderr)
                return 1
            finally:
                _private(out)  # copies (shutil.copy) keep their source's mode: once more at the end
    finally:
        os.umask(umask)


def _private(out: Path) -> None:
    """OUT 0700, and nothing in it readable by others (an OUT of an earlier version was 0755/0644)."""
    os.chmod(out, 0o700)
    for folder, dirs, files in os.walk(out):
        for name in dirs + files:
            path = os.path.join(folder, name)
            mode = os.lstat(path).st_mode
            if not stat.S_ISLNK(mode) and mode & 0o077:
                os.chmod(path, stat.S_IMODE(mode) & ~0o077)


def normalize_db_url(url: str | None) -> str | None:
    """``postgresql://…`` with the driver that is installed (SQLAlchemy 2.1 defaults to psycopg 3)."""
    if not url:
        return url
    import importlib.util

    for prefix in ("postgresql://", "postgres://"):
        if url.startswith(prefix) and importlib.util.find_spec("psycopg") is None \
                and importlib.util.find_spec("psycopg2") is not None:
            return "postgresql+psycopg2://" + url[len(prefix):]
    return url


@dataclass
class _Run:
    """One invocation: its options, folders and grading settings."""

    args: argparse.Namespace
    out: Path
    course: Path
    settings: dict
    chapters: list[str]
    tmpl: Path | None = None  # OUT/course, once built
    mhash: str = ""           # of the masters and the course config
    roster: object = None     # lms.Roster with --lms

    @property
    def notebooks(self) -> list[str]:
        return [f"{c}.ipynb" for c in self.chapters]


def _main(args, out: Path, bin_dir: str) -> int:
    args.db = normalize_db_url(args.db)
    course = (args.course or _default_course()).resolve()
    settings = {"timeout": args.timeout, "notebook_budget": args.notebook_budget,
                "max_output_bytes": args.max_output, "sandbox": not args.no_sandbox,
                "bin_dir": bin_dir, "out": str(out), "memory": _size(args.memory),
                "nproc": args.nproc, "kernel_data_dir": str(out / "kernels")}
    chapters = [p.stem for p in sorted((course / "source" / ASSIGNMENT).glob("[0-9][0-9]_*.ipynb"))]
    run = _Run(args, out, course, settings, chapters)
    if args.lms:  # read the roster before grading anything: a wrong file stops the run at once
        from . import lms

        try:
            run.roster = lms.Roster.read(args.roster, args.lms)
            run.roster.key_columns(args.roster_key)
        except lms.RosterError as exc:
            print(f"lecture5-grade: {exc}", file=sys.stderr)
            return 2
    if args.export_only:
        return _export_only(run)
    batch = _gather(run)
    run.tmpl, run.mhash = _build_course(course, out, args.db, settings)
    if settings["sandbox"] and not _prepare_sandbox(run):
        return EXIT_REFUSED
    store = StateStore(out)
    dbstore = DbStore(args.db) if args.db else None
    todo, records = _plan(run, batch, store)
    interrupted = False
    if todo:
        try:
            _grade_all(run, todo, store, dbstore, records)
        except KeyboardInterrupt:
            interrupted = True
    if dbstore:
        dbstore.close()
    return _report(run, batch, records, interrupted)


def _export_only(run: _Run) -> int:
    args, out = run.args, run.out
    records = DbStore(args.db).all() if args.db else StateStore(out).all()
    if args.submissions is not None:
        batch, _ = intake.gather(args.submissions, args.regexp, run.notebooks)
        for student in batch:
            records.setdefault(student, pending_record(student, "no record: not graded by any shard yet"))
    write_csv(out / "grades.csv", list(records.values()), run.chapters)
    print(summary(list(records.values())))
    print(f"grades: {out / 'grades.csv'}")
    _write_lms(run, list(records.values()))
    return 0


def _write_lms(run: _Run, rows: list[StudentRecord]) -> None:
    """With ``--lms``: ``OUT/lms-<lms>.csv`` from the roster, and its lists (printed, and in
    ``OUT/lms-<lms>.txt``)."""
    if not run.args.lms:
        return
    from . import lms

    result = lms.fill(run.roster, rows, run.args.lms_column, run.args.roster_key)
    dest = run.out / lms.LMS[run.args.lms]["file"]
    lms.write(result, dest, run.roster)
    text = lms.report(result, dest)
    dest.with_suffix(".txt").write_text(text + "\n", encoding="utf-8")
    print(text)
    print(f"{run.args.lms} import file: {dest}")


def _gather(run: _Run) -> dict[str, intake.Submission]:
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


def _prepare_sandbox(run: _Run) -> bool:
    """Install the sandbox kernel spec and probe its walls; False (and why, on stderr) if it fails."""
    import lecture5

    from . import sandbox

    out, settings = run.out, run.settings
    protected = _protected_paths(run.course, out, run.args.submissions)
    sandbox.install_kernel_spec(out / "kernels", sandbox.SandboxSettings(
        memory_bytes=settings["memory"], nproc=settings["nproc"],
        readonly=sandbox.interpreter_paths(), protected=protected))
    uid = sandbox.sandbox_uid(99)
    pkg = Path(lecture5.__file__).resolve().parent
    try:
        sandbox.probe(out / "kernels", out / "work" / "probe", uid, sensitive=protected,
                      write_tests=[str(Path(sys.prefix) / "l5-sandbox-write-test"),
                                   str(pkg / "l5-sandbox-write-test"), str(out / "l5-sandbox-write-test"),
                                   "/l5-sandbox-write-test"])
    except sandbox.SandboxError as exc:
        print(f"lecture5-grade: refusing to grade: {exc}.\n"
              "Student code must run in the sandbox (bubblewrap + prlimit, see docs/ta-guide.md): "
              "install bubblewrap, check --memory/--nproc, or pass --no-sandbox only if you trust every submission.",
              file=sys.stderr)
        return False
    finally:
        _remove_work(out, ["probe"])
    return True


def _settings_hash(run: _Run) -> str:
    """Of everything besides a student's files that makes a grade: a change grades everyone again."""
    a, s = run.args, run.settings
    return hashlib.sha256(json.dumps(
        [GRADER_VERSION, run.mhash, a.timeout, a.notebook_budget, a.max_output,
         s["sandbox"], s["memory"], a.nproc], sort_keys=True).encode()).hexdigest()


def _plan(run: _Run, batch: dict, store: StateStore) -> tuple[list, dict[str, StudentRecord]]:
    """Keep every original; ``(todo, kept)``: the students to grade, the records still good."""
    args = run.args
    released = {p.stem: load(p) for p in sorted((run.tmpl / "release" / ASSIGNMENT).glob("*.ipynb"))}
    settings_hash = _settings_hash(run)
    todo, records = [], {}
    for student, sub in sorted(batch.items()):
        intake.keep_original(sub, run.out / "originals")
        fingerprint = hashlib.sha256((sub.fingerprint() + settings_hash).encode()).hexdigest()
        old = store.get(student)
        if old and old.fingerprint == fingerprint and old.fresh \
                and not args.force and student not in args.regrade:
            records[student] = old
            continue
        todo.append((student, intake.plan_student(sub, released), fingerprint))
    unknown = sorted(set(args.regrade) - set(batch))
    if unknown:
        print(f"warning: --regrade {', '.join(unknown)}: not in SUBMISSIONS", file=sys.stderr)
    if records:
        print(f"{len(records)} students already graded with these files and masters: kept")
    return todo, records


def _report(run: _Run, batch: dict, records: dict[str, StudentRecord], interrupted: bool) -> int:
    """grades.csv with a row for every student in the batch, the summary; the exit code."""
    out = run.out
    for student in batch:
        records.setdefault(student, pending_record(
            student, "not graded yet (the run was interrupted; rerun to resume)"))
    rows = [records[s] for s in sorted(batch)]
    from . import similarity  # OUT/similarity.csv and .html; similar answers named in problems, scores untouched
    similarity.flag(rows, similarity.for_batch(out, batch, run.tmpl, run.args.similarity_threshold))
    write_csv(out / "grades.csv", rows, run.chapters)
    text = summary(rows)
    (out / "summary.txt").write_text(text + "\n", encoding="utf-8")
    print(text)
    print(f"grades: {out / 'grades.csv'}   feedback: {out / 'feedback'}/<student>/")
    _write_lms(run, rows)
    if interrupted:
        print("interrupted: finished students are kept; run the same command again to resume",
              file=sys.stderr)
        return 130
    return 0


class _Workers:
    """The grading processes (spawned) and their queues: students out, events back."""

    def __init__(self, run: _Run, todo: list):
        import multiprocessing as mp

        self.run = run
        self.ctx = mp.get_context("spawn")
        self.tasks, self.results = self.ctx.Queue(), self.ctx.Queue()
        self.procs, self.current = {}, {}  # worker -> process, worker -> student it grades
        self.started: set[int] = set()      # workers whose course OUT/work/w<k> was made
        for item in todo:
            self.tasks.put(item)
        for k in range(min(run.args.workers, len(todo))):
            self.start(k)

    def start(self, k: int) -> None:
        """Start worker ``k``, with one end-of-work marker for it behind the students."""
        from .worker import worker_main

        run = self.run
        root, db = _worker_course(run.tmpl, run.out, k, run.mhash, run.args.db)
        self.started.add(k)
        p = self.ctx.Process(target=worker_main, name=f"lecture5-grade-w{k}", daemon=True,
                             args=(k, str(root), str(run.course / "nbgrader_config.py"), db,
                                   run.settings, self.tasks, self.results))
        p.start()
        self.procs[k] = p
        self.tasks.put(None)

    def finished(self, left: set[str]) -> list[StudentRecord]:
        """Wait up to a second; the records finished meanwhile, the students of dead workers too."""
        try:
            kind, k, payload = self.results.get(timeout=1.0)
        except queue.Empty:
            return self._reap(left)
        if kind == "fatal":
            raise RuntimeError(f"grading worker {k} could not start:\n{payload}")
        if kind == "start":
            self.current[k] = payload
        elif kind == "done":
            self.current.pop(k, None)
            return [payload]
        return []

    def _reap(self, left: set[str]) -> list[StudentRecord]:
        """A not-gradable record for each student whose worker died; new workers while work is left."""
        dead, left = [], set(left)
        for k, p in list(self.procs.items()):
            if p.is_alive():
                continue
            student = self.current.pop(k, None)
            if student in left:
                left.discard(student)
                dead.append(StudentRecord(student, Status.NOT_GRADABLE, problems=[
                    f"the grading worker died while grading {student} (exit code {p.exitcode}); "
                    "rerun to retry"]))
            del self.procs[k]
            if left and not self.tasks.empty():
                self.start(k)
        if not self.procs and left:
            raise RuntimeError("every grading worker died; see OUT/logs")
        return dead

    def close(self) -> None:
        # Tasks no worker took (an interrupted run) must not keep this process from exiting.
        self.tasks.cancel_join_thread()
        self.results.cancel_join_thread()
        for p in self.procs.values():
            if p.is_alive():
                p.terminate()
        for p in self.procs.values():
            p.join(timeout=10)
            if p.is_alive():
                p.kill()
                p.join(timeout=10)
        # The worker courses hold copies of the masters (source/) and, with SQLite, gradebooks
        # with the hidden tests: gone with the run. Resuming needs only OUT/state and OUT/course.
        _remove_work(self.run.out, [f"w{k}" for k in sorted(self.started)])


def _remove_work(out: Path, names: list[str]) -> None:
    """Remove ``OUT/work/<name>`` for each name, and ``OUT/work`` once it is empty."""
    for name in names:
        shutil.rmtree(out / "work" / name, ignore_errors=True)
    try:
        (out / "work").rmdir()
    except OSError:  # not empty, or not there
        pass


def _grade_all(run: _Run, todo: list, store: StateStore, dbstore: DbStore | None,
               records: dict[str, StudentRecord]) -> None:
    """Grade ``todo`` on the workers; record each finished student at once."""
    from tqdm import tqdm

    workers = _Workers(run, todo)
    bar = tqdm(total=len(todo), unit="student", desc="grading", disable=run.args.no_progress,
               dynamic_ncols=True)
    left = {s for s, _, _ in todo}
    problems = 0
    try:
        while left:
            for record in workers.finished(left):
                store.put(record)
                if dbstore:
                    dbstore.put(record)
                records[record.student] = record
                left.discard(record.student)
                problems += record.status != Status.GRADED
                bar.update(1)
                bar.set_postfix(problems=problems, refresh=False)
    finally:
        bar.close()
        workers.close()


if __name__ == "__main__":
    sys.exit(main())

"""One grading worker: nbgrader in-process, one student at a time, in a course of its own.

A worker owns the folder ``OUT/work/w<k>/``: a complete nbgrader course (masters in
``source/``, ``release/``, and, with the default SQLite gradebook, a ``gradebook.db``
that no other process opens). It grades the students it is handed, one after the other,
and hands back one record per student. Nothing of one student touches another:
each notebook runs in a fresh sandboxed kernel whose only writable folder is an empty
scratch folder.

Each notebook is autograded on its own (nbgrader's ``--notebook``), so a kernel that
dies in chapter 5 costs that chapter, not the whole submission; nbgrader removes a
failed notebook, and the worker names why from :data:`~lecture5.grading.execute.EVENTS`
and nbgrader's log — a failure is never scored as 0.
"""

from __future__ import annotations

import io
import logging
import os
import shutil
import time
import traceback
from pathlib import Path

from ..notebook import ASSIGNMENT, cell_label, cells, load
from . import execute as ex
from . import logins, sandbox
from .intake import NotebookPlan, read_notebook
from .pipeline import nbgrader_config
from .results import ChapterResult, ChapterState, Status, StudentRecord
from .scan import changed_test_cells, course_answer_uses, scan_flags
from .settings import GradingSettings

__all__ = ["Grader", "status_of", "worker_main"]


def status_of(chapters: dict[str, ChapterResult], problems: list[str]) -> Status:
    """A student's status from their chapters and the problems named.

    A chapter that failed makes the student not gradable; else a missing chapter makes the
    submission incomplete; else any problem is named in the status.

    Examples
    --------
    >>> graded = ChapterResult(ChapterState.GRADED, 3.0, 3.0)
    >>> status_of({"03_return": graded}, []), status_of({"03_return": graded}, ["renamed"])
    (<Status.GRADED: 'graded'>, <Status.PROBLEMS: 'graded-with-problems'>)
    >>> status_of({"03_return": graded, "05_bellman": ChapterResult(ChapterState.MISSING)}, [])
    <Status.MISSING: 'missing-notebooks'>
    """
    states = {c.state for c in chapters.values()}
    if ChapterState.FAILED in states:
        return Status.NOT_GRADABLE
    if ChapterState.MISSING in states:
        return Status.MISSING
    return Status.PROBLEMS if problems else Status.GRADED


class _ListHandler(logging.Handler):
    def __init__(self):
        super().__init__(logging.INFO)
        self.stream = io.StringIO()
        self.setFormatter(logging.Formatter("[%(levelname)s] %(message)s"))

    def emit(self, record):
        try:
            self.stream.write(self.format(record) + "\n")
        except Exception:  # noqa: BLE001
            pass


class Grader:
    """Grades students in one worker course. Build once per worker process."""

    def __init__(self, root: Path, course_config: Path, db_url: str, settings: GradingSettings,
                 worker: int = 0):
        from nbgrader.coursedir import CourseDirectory

        self.root = Path(root)
        self.worker = worker
        self.settings = settings
        self.db_url = db_url
        self.config = nbgrader_config(Path(course_config), self.root, db_url, settings)
        self.coursedir = CourseDirectory(config=self.config)
        self.uid = None
        self._kernels = 0  # kernels started: each gets runtime/k<n>
        self.kernel_log = settings.log_dir / f"kernels-w{worker}.log" if settings.out else None
        if settings.sandbox:
            self.uid = sandbox.sandbox_uid(worker)
            (self.root / "runtime").mkdir(mode=0o700, exist_ok=True)  # the kernels' own folders go inside
            data_dir = str(settings.kernel_data_dir)
            os.environ["JUPYTER_PATH"] = data_dir + os.pathsep + os.environ.get("JUPYTER_PATH", "")
            os.environ["JUPYTER_RUNTIME_DIR"] = str(self.root / "runtime")
            settings.log_dir.mkdir(parents=True, exist_ok=True)
        self.source = self.root / "source" / ASSIGNMENT
        self.release = self.root / "release" / ASSIGNMENT
        self.released = {p.stem: load(p) for p in sorted(self.release.glob("*.ipynb"))}
        self.log = logging.getLogger(f"lecture5.grading.w{worker}")
        self.log.propagate = False
        self.log.setLevel(logging.INFO)

    # -- nbgrader steps --------------------------------------------------------------
    def _run(self, converter_cls, student: str, notebook: str = "*", **attrs) -> tuple[bool, str]:
        handler = _ListHandler()
        self.log.addHandler(handler)
        self.coursedir.student_id = student
        self.coursedir.notebook_id = notebook
        self.coursedir.assignment_id = ASSIGNMENT
        ok = True
        try:
            app = converter_cls(coursedir=self.coursedir, config=self.config, log=self.log)
            app.force = True
            for key, value in attrs.items():
                setattr(app, key, value)
            app.start()
        except Exception as exc:  # noqa: BLE001 — nbgrader raises NbGraderException after logging
            ok = False
            self.log.error("%s: %s", type(exc).__name__, exc)
        finally:
            self.log.removeHandler(handler)
            self.coursedir.student_id = "*"
            self.coursedir.notebook_id = "*"
        return ok, handler.stream.getvalue()

    def _clean(self, student: str) -> None:
        for step in ("submitted", "autograded", "feedback"):
            path = self.root / step / student
            if path.exists():
                shutil.rmtree(path)

    # -- one student -------------------------------------------------------------------
    def grade(self, student: str, plan: NotebookPlan, out_feedback: Path, log_dir: Path) -> StudentRecord:
        """Grade one student; return the record that becomes their CSV row."""
        from nbgrader.converters import GenerateFeedback

        started = time.monotonic()
        self._clean(student)
        problems: list[str] = list(plan.notes)
        # worked under another login? read from what the submission carries, before anything re-runs it
        problems += logins.worked_as_problems(student, plan)
        chapters = self._submit(student, plan, problems)
        # the personal numbers are the submitter's: for the grade cells judged here, in the grader's own
        # process, and (passed through the sandbox's cleared environment) for the student's kernel
        saved = os.environ.get(sandbox.STUDENT_VAR)
        os.environ[sandbox.STUDENT_VAR] = student
        try:
            logs = self._autograde_all(student, plan, chapters, problems)
        finally:
            if saved is None:
                os.environ.pop(sandbox.STUDENT_VAR, None)
            else:
                os.environ[sandbox.STUDENT_VAR] = saved
        self._read_scores(student, chapters)
        if any(c.graded for c in chapters.values()):
            ok, log = self._run(GenerateFeedback, student)
            logs.append(f"==== generate_feedback\n{log}")
            problems += self._publish_feedback(student, plan, out_feedback)
        problems += [c.why for c in chapters.values() if not c.graded]
        log_dir.mkdir(parents=True, exist_ok=True)
        (log_dir / f"{student}.log").write_text("\n".join(logs), encoding="utf-8")
        score = sum(c.score for c in chapters.values() if c.graded)
        status = status_of(chapters, problems)
        record = StudentRecord(
            student, status,
            score=None if status == Status.NOT_GRADABLE else round(score, 4),
            max_score=round(sum(c.max_score or 0.0 for c in chapters.values()), 4),
            problems=problems, chapters=chapters,
            seconds=round(time.monotonic() - started, 2), worker=self.worker)
        _write_student_feedback_summary(out_feedback / student, record)
        return record

    def _submit(self, student: str, plan: NotebookPlan, problems: list[str]) -> dict[str, ChapterResult]:
        """Put the student's notebooks into ``submitted/``, scan them; the chapters not to grade."""
        submitted = self.root / "submitted" / student / ASSIGNMENT
        submitted.mkdir(parents=True)
        chapters: dict[str, ChapterResult] = {}
        for stem in self.released:
            if stem in plan.unreadable:
                chapters[stem] = ChapterResult(ChapterState.FAILED, why=plan.unreadable[stem])
            elif stem not in plan.use:
                chapters[stem] = ChapterResult(ChapterState.MISSING, why=f"{stem}.ipynb is missing")
        for stem, (name, data) in plan.use.items():
            (submitted / f"{stem}.ipynb").write_bytes(data)
            nb, _ = read_notebook(data)
            master = self._master(stem)
            for label, what in scan_flags(nb, master):
                problems.append(f"possible check tampering in {stem} cell {label} ({what})")
            for lab, why in course_answer_uses(nb, master).items():
                problems.append(f"{stem}: {lab} earns no points ({why})")
            for change in changed_test_cells(nb, self.released[stem]):
                problems.append(f"{stem}: {change}")
        return chapters

    def _master(self, stem: str) -> dict:
        cache = self.__dict__.setdefault("_masters", {})
        if stem not in cache:
            path = self.source / f"{stem}.ipynb"
            cache[stem] = load(path) if path.exists() else {"cells": []}
        return cache[stem]

    def _autograde_all(self, student: str, plan: NotebookPlan, chapters: dict,
                       problems: list[str]) -> list[str]:
        """Autograde each submitted notebook on its own; fill ``chapters``; return the logs."""
        from nbgrader.converters import Autograde

        logs = []
        for stem in sorted(plan.use):
            ok, log = self._autograde_one(Autograde, student, stem)
            logs.append(f"==== autograde {stem}\n{log}")
            events = list(ex.EVENTS)
            graded = (self.root / "autograded" / student / ASSIGNMENT / f"{stem}.ipynb").exists()
            if not graded:
                chapters[stem] = ChapterResult(ChapterState.FAILED, why=_failure_reason(stem, events, log))
                continue
            chapters[stem] = ChapterResult(ChapterState.GRADED)
            problems += _event_problems(stem, events)
            problems += self._output_problems(student, stem)
        return logs

    def _autograde_one(self, Autograde, student: str, stem: str) -> tuple[bool, str]:
        # one kernel: an empty scratch folder and a runtime folder (connection file, ipc
        # sockets) of its own, both made fresh for it and removed once it has stopped
        scratch = self.root / "scratch" / student
        self._kernels += 1
        runtime = self.root / "runtime" / f"k{self._kernels}"
        ipc = self.config.KernelManager.get("transport") == "ipc"   # always with the sandbox, and on POSIX
        if self.settings.sandbox:
            sandbox.prepare_scratch(scratch, self.uid)
            sandbox.prepare_runtime(runtime, self.uid)
            sandbox.set_kernel_env(os.environ, scratch, self.uid, self.kernel_log, student)  # the launcher reads them
            os.environ["JUPYTER_RUNTIME_DIR"] = str(runtime)
        elif ipc:
            sandbox.prepare_runtime(runtime, None)  # --no-sandbox: the sockets still get their own folder
        if ipc:
            # nbclient builds the kernel manager from the converter's config, built anew in _run
            self.config.KernelManager.ip = str(runtime / "kernel")
            self.config.KernelManager.connection_file = str(runtime / "kernel.json")
        try:
            return self._run(Autograde, student, stem)
        finally:
            for path in (scratch, runtime):
                if path.exists():
                    shutil.rmtree(path, ignore_errors=True)

    def _output_problems(self, student: str, stem: str) -> list[str]:
        nb = load(self.root / "autograded" / student / ASSIGNMENT / f"{stem}.ipynb")
        out = []
        for index, cell in enumerate(nb["cells"]):
            for o in cell.get("outputs", []):
                if o.get("output_type") != "error":
                    continue
                label = cell_label(cell, index)
                if o.get("ename") == "MemoryError":
                    out.append(f"out of memory in {stem} cell {label} (memory limit)")
                elif o.get("ename") == "KernelError":
                    out.append(f"the kernel did not answer the grader in {stem} cell {label} "
                               f"({str(o.get('evalue', ''))[:120]})")
        return out

    def _read_scores(self, student: str, chapters: dict[str, ChapterResult]) -> None:
        from nbgrader.api import Gradebook, MissingEntry

        with Gradebook(self.db_url, self.coursedir.course_id) as gb:
            assignment = gb.find_assignment(ASSIGNMENT)
            maxima = {nb.name: nb.max_score for nb in assignment.notebooks}
            for stem, c in chapters.items():
                c.max_score = float(maxima.get(stem, 0.0))
                if not c.graded:
                    # Never leave a stale or fake 0 in the gradebook for a notebook we could not grade.
                    try:
                        sub = gb.find_submission_notebook(stem, ASSIGNMENT, student)
                        for grade in sub.grades:
                            grade.auto_score = None
                        gb.db.commit()
                    except MissingEntry:
                        pass
                    continue
                sub = gb.find_submission_notebook(stem, ASSIGNMENT, student)
                c.score = float(sub.score)
                c.cells = {g.name: (None if g.score is None else float(g.score)) for g in sub.grades}

    def _publish_feedback(self, student: str, plan: NotebookPlan, out_feedback: Path) -> list[str]:
        problems = []
        src = self.root / "feedback" / student / ASSIGNMENT
        dest = out_feedback / student
        if dest.exists():
            shutil.rmtree(dest)
        dest.mkdir(parents=True)
        for page in sorted(src.glob("*.html")):
            stem = page.stem
            own = set()
            if stem in plan.use:
                nb, _ = read_notebook(plan.use[stem][1])
                for cell in cells(nb or {}):
                    own |= {ln.strip() for ln in cell.source.splitlines()}
            text = page.read_text(encoding="utf-8")
            leaks = [ln for ln in ex.leaked_lines(text, self.source / f"{stem}.ipynb",
                                                  self.release / f"{stem}.ipynb") if ln not in own]
            if leaks:
                problems.append(f"feedback for {stem} withheld: it would quote {len(leaks)} "
                                "hidden-test line(s)")
                continue
            shutil.copy(page, dest / page.name)
        return problems


def _failure_reason(stem: str, events: list[dict], log: str) -> str:
    for e in reversed(events):
        if e["kind"] == "died":
            how = _exit_words(e.get("exit"))
            return f"kernel died in {stem} cell {e['cell']}{how}, so {stem} could not be graded"
        if e["kind"] == "unresponsive":
            return (f"timeout in {stem} cell {e['cell']} and the kernel did not respond to the "
                    f"interrupt, so {stem} could not be graded")
    lines = [ln for ln in log.splitlines() if "[ERROR]" in ln and "Traceback" not in ln]
    detail = lines[-1].replace("[ERROR] ", "")[:200] if lines else "see the log"
    return f"nbgrader could not grade {stem} ({detail})"


def _exit_words(code) -> str:
    if code is None:
        return ""
    signals = {-11: "segmentation fault", 139: "segmentation fault", -9: "killed", 137: "killed",
               -6: "aborted", 134: "aborted"}
    if code in signals:
        return f" ({signals[code]})"
    return f" (exit code {code})"


def _event_problems(stem: str, events: list[dict]) -> list[str]:
    words = {"timeout": "timeout in {stem} cell {cell}",
             "output": "huge output in {stem} cell {cell} (truncated)",
             "budget": "{stem} used up its time budget at cell {cell}, later cells were not run",
             "unresponsive": "timeout in {stem} cell {cell}; the kernel did not respond to the interrupt"}
    out = []
    for e in events:
        if e["kind"] in words:
            text = words[e["kind"]].format(stem=stem, cell=e["cell"], what=e.get("what", ""))
            if text not in out:
                out.append(text)
    return out


def _write_student_feedback_summary(folder: Path, record: StudentRecord) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    lines = [f"Lecture 5 — grading summary for {record.student}",
             f"status: {record.status.value}",
             f"score: {'-' if record.score is None else record.score} / {record.max_score}", ""]
    for stem, c in record.chapters.items():
        pts = f"{c.score:g} / {c.max_score:g}" if c.graded else c.state.value
        lines.append(f"  {stem}: {pts}")
    if record.problems:
        lines += ["", "notes from the grader:"] + [f"  - {p}" for p in record.problems]
    (folder / "summary.txt").write_text("\n".join(lines) + "\n", encoding="utf-8")


def worker_main(worker: int, root: str, course_config: str, db_url: str, settings: GradingSettings,
                tasks, results) -> None:
    """Process entry: take ``(student, plan)`` tasks until ``None``; put records back."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the main process decides; it terminates us
    if settings.bin_dir:
        os.environ["PATH"] = settings.bin_dir + os.pathsep + os.environ.get("PATH", "")
    logging.getLogger("traitlets").setLevel(logging.ERROR)
    import warnings

    # nbgrader's own SQLAlchemy and nbformat warnings are noise to a TA; the log keeps nbgrader's messages
    warnings.filterwarnings("ignore", module=r"nbgrader(\..*)?$")
    warnings.filterwarnings("ignore", message=r".*(missing an id field|not in session).*")
    try:
        grader = Grader(Path(root), Path(course_config), db_url, settings, worker)
    except Exception:  # noqa: BLE001
        results.put(("fatal", worker, traceback.format_exc()))
        return
    results.put(("ready", worker, None))
    while True:
        task = tasks.get()
        if task is None:
            break
        student, plan, fingerprint = task
        results.put(("start", worker, student))
        try:
            record = grader.grade(student, plan, settings.feedback_dir, settings.log_dir)
        except Exception:  # noqa: BLE001 — a grader bug must never look like a score
            record = StudentRecord(
                student, Status.NOT_GRADABLE, worker=worker, traceback=traceback.format_exc(),
                problems=["internal grader error (see the log): "
                          + traceback.format_exc().strip().splitlines()[-1]])
        record.fingerprint = fingerprint
        results.put(("done", worker, record))

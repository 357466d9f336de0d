"""The batch: the grading processes, the queues between them, the progress bar.

The main process puts ``(student, plan, fingerprint)`` tasks on one queue; each worker
(:func:`lecture5.grading.worker.worker_main`, a spawned process with a course of its own,
:func:`~lecture5.grading.build.worker_course`) takes one student at a time and puts
events back: ``start``, ``done`` with the record, or ``fatal``. :func:`grade_all` records
each finished student at once (``OUT/state/``, and the shared table with ``--db``), so an
interrupted run resumes; a worker that dies costs only the student it held, who is
recorded as not gradable, and a new worker takes its place while work is left.
"""

from __future__ import annotations

import multiprocessing as mp
import queue

from tqdm import tqdm

from .build import remove_work, worker_course
from .plan import Run
from .results import DbStore, StateStore, Status, StudentRecord
from .worker import worker_main

__all__ = ["Workers", "grade_all", "died_record"]


class Workers:
    """The grading processes (spawned) and their queues: students out, events back."""

    def __init__(self, run: Run, todo: list):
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
        run = self.run
        root, db = worker_course(run.tmpl, run.out, k, run.mhash, run.args.db)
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
                dead.append(died_record(student, p.exitcode))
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
        remove_work(self.run.out, [f"w{k}" for k in sorted(self.started)])


def died_record(student: str, exitcode: int | None) -> StudentRecord:
    """The record of a student whose grading worker died: not gradable, never a score."""
    return StudentRecord(student, Status.NOT_GRADABLE, problems=[
        f"the grading worker died while grading {student} (exit code {exitcode}); rerun to retry"])


def grade_all(run: Run, todo: list, store: StateStore, dbstore: DbStore | None,
              records: dict[str, StudentRecord]) -> None:
    """Grade ``todo`` on the workers; record each finished student at once."""
    workers = Workers(run, todo)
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

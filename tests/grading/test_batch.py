"""The batch (lecture5.grading.batch): the worker pool, its queues, a worker that dies, the records.

The workers here are real spawned processes running a stand-in for
:func:`lecture5.grading.worker.worker_main` that speaks the same queue protocol, so the pool is
tested without nbgrader or a kernel (test_cli.py grades real batches).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import pytest

from lecture5.grading import batch
from lecture5.grading.plan import Run
from lecture5.grading.results import StateStore, Status, StudentRecord
from lecture5.grading.settings import GradingSettings


def fake_worker(worker, root, course_config, db_url, settings, tasks, results):
    """worker_main's protocol: ready, then start/done per task until None; 'crash' kills the process."""
    results.put(("ready", worker, None))
    while True:
        task = tasks.get()
        if task is None:
            break
        student, plan, fingerprint = task
        results.put(("start", worker, student))
        if student.startswith("crash"):
            results.close()        # "start" reaches the main process first, as when a real worker
            results.join_thread()  # dies while grading (in nbgrader, in a kernel's client)
            os._exit(3)
        record = StudentRecord(student, Status.GRADED, 1.0, 1.0, worker=worker, fingerprint=fingerprint)
        results.put(("done", worker, record))


def broken_worker(worker, root, course_config, db_url, settings, tasks, results):
    results.put(("fatal", worker, "Traceback: no course"))


def _run(tmp_path: Path, workers: int) -> Run:
    args = argparse.Namespace(workers=workers, db=None, no_progress=True)
    run = Run(args, GradingSettings(out=tmp_path / "out", sandbox=False), tmp_path / "course", ["01_one"])
    run.tmpl, run.mhash = tmp_path / "out" / "course", "h"
    return run


@pytest.fixture
def pool(monkeypatch, tmp_path):
    def worker_course(tmpl, out, k, mhash, db_url):
        root = out / "work" / f"w{k}"
        root.mkdir(parents=True, exist_ok=True)
        return root, "sqlite://"

    monkeypatch.setattr(batch, "worker_course", worker_course)
    monkeypatch.setattr(batch, "worker_main", fake_worker)
    return tmp_path


class _Db:
    """The shared results table (``--db``): what was put in it."""

    def __init__(self):
        self.students = []

    def put(self, record):
        self.students.append(record.student)


def test_every_student_is_recorded_once(pool):
    run = _run(pool, workers=2)
    todo = [(s, None, f"fp-{s}") for s in ("ann", "ben", "cat", "dan", "eve")]
    store, db, records = StateStore(run.out), _Db(), {}
    batch.grade_all(run, todo, store, db, records)
    assert sorted(db.students) == ["ann", "ben", "cat", "dan", "eve"]
    assert sorted(records) == ["ann", "ben", "cat", "dan", "eve"]
    assert {r.status for r in records.values()} == {Status.GRADED}
    assert {s: r.fingerprint for s, r in store.all().items()} == {s: f"fp-{s}" for s, _, _ in todo}
    assert {r.worker for r in records.values()} <= {0, 1}
    assert not (run.out / "work").exists()  # the worker courses are gone with the run


def test_a_dying_worker_costs_only_its_student_and_is_replaced(pool):
    run = _run(pool, workers=1)
    todo = [(s, None, "fp") for s in ("ann", "crash-ben", "cat")]
    records = {}
    batch.grade_all(run, todo, StateStore(run.out), None, records)
    assert records["ann"].status is Status.GRADED and records["cat"].status is Status.GRADED
    died = records["crash-ben"]
    assert died.status is Status.NOT_GRADABLE and died.score is None
    assert died.problems == ["the grading worker died while grading crash-ben (exit code 3); rerun to retry"]
    assert StateStore(run.out).get("crash-ben").status is Status.NOT_GRADABLE


def test_a_worker_that_cannot_start_stops_the_batch(pool, monkeypatch):
    monkeypatch.setattr(batch, "worker_main", broken_worker)
    run = _run(pool, workers=1)
    with pytest.raises(RuntimeError, match="grading worker 0 could not start:\nTraceback: no course"):
        batch.grade_all(run, [("ann", None, "fp")], StateStore(run.out), None, {})


def test_died_record():
    rec = batch.died_record("zoe", -9)
    assert rec.status is Status.NOT_GRADABLE and rec.score is None and "exit code -9" in rec.problems[0]
    assert rec.fresh  # a worker that died is the submission's doing: not retried unless asked

"""The plan of a run (lecture5.grading.plan): this shard's students, who is graded, whose record stands."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from nbformat.v4 import new_code_cell, new_notebook

from lecture5.grading import intake, plan
from lecture5.grading.results import StateStore, Status, StudentRecord
from lecture5.grading.settings import GradingSettings
from lecture5.grading.shard import shard_of
from lecture5.notebook import ASSIGNMENT

STUDENTS = ("ann", "ben", "cat", "dan", "eve", "fay")


def _nb(text: str) -> bytes:
    return json.dumps(new_notebook(cells=[new_code_cell(text)])).encode()


def _setup(tmp_path: Path, **options) -> tuple[plan.Run, Path]:
    subs = tmp_path / "subs"
    for s in STUDENTS:
        (subs / s).mkdir(parents=True)
        (subs / s / "01_one.ipynb").write_bytes(_nb(f"x = '{s}'"))
    rel = tmp_path / "out" / "course" / "release" / ASSIGNMENT
    rel.mkdir(parents=True)
    (rel / "01_one.ipynb").write_bytes(_nb("x = None"))
    args = argparse.Namespace(submissions=subs, regexp=intake.DEFAULT_REGEXP, shard=None, force=False,
                              regrade=[])
    for key, value in options.items():
        setattr(args, key, value)
    run = plan.Run(args, GradingSettings(out=tmp_path / "out"), tmp_path / "course", ["01_one"])
    run.tmpl, run.mhash = tmp_path / "out" / "course", "masters-hash"
    return run, subs


def test_gather_keeps_only_this_shard(tmp_path):
    run, _ = _setup(tmp_path)
    assert sorted(plan.gather(run)) == list(STUDENTS)
    for k in (1, 2):
        run.args.shard = (k, 2)
        assert sorted(plan.gather(run)) == sorted(s for s in STUDENTS if shard_of(s, 2) == k)
    assert run.notebooks == ["01_one.ipynb"] and run.out == tmp_path / "out"


def test_a_first_run_grades_everyone_and_keeps_the_originals(tmp_path):
    run, _ = _setup(tmp_path)
    todo, kept = plan.plan(run, plan.gather(run), StateStore(run.out))
    assert [t[0] for t in todo] == sorted(STUDENTS) and kept == {}
    student, notebook_plan, fp = todo[0]
    assert "01_one" in notebook_plan.use and len(fp) == 64
    assert all(any((run.out / "originals" / s).iterdir()) for s in STUDENTS)


def _record_all(run, todo):
    store = StateStore(run.out)
    for student, _, fp in todo:
        store.put(StudentRecord(student, Status.GRADED, 1.0, 1.0, fingerprint=fp))
    return store


def test_a_rerun_keeps_every_record_and_a_change_grades_again(tmp_path, capsys):
    run, subs = _setup(tmp_path)
    todo, _ = plan.plan(run, plan.gather(run), StateStore(run.out))
    store = _record_all(run, todo)
    again, kept = plan.plan(run, plan.gather(run), store)
    assert again == [] and sorted(kept) == sorted(STUDENTS)
    assert "6 students already graded" in capsys.readouterr().out
    (subs / "ben" / "01_one.ipynb").write_bytes(_nb("x = 'a new upload'"))  # new files: ben again
    again, kept = plan.plan(run, plan.gather(run), store)
    assert [t[0] for t in again] == ["ben"] and "ben" not in kept
    run.settings = GradingSettings(out=run.out, nproc=64)                   # new settings: everyone
    assert len(plan.plan(run, plan.gather(run), store)[0]) == len(STUDENTS)


def test_force_and_regrade(tmp_path, capsys):
    run, _ = _setup(tmp_path)
    store = _record_all(run, plan.plan(run, plan.gather(run), StateStore(run.out))[0])
    run.args.regrade = ["cat", "zed"]
    todo, kept = plan.plan(run, plan.gather(run), store)
    assert [t[0] for t in todo] == ["cat"] and len(kept) == 5
    assert "--regrade zed: not in SUBMISSIONS" in capsys.readouterr().err
    run.args.regrade, run.args.force = [], True
    assert len(plan.plan(run, plan.gather(run), store)[0]) == len(STUDENTS)


def test_pending_and_failed_graders_are_graded_again(tmp_path):
    run, _ = _setup(tmp_path)
    todo, _ = plan.plan(run, plan.gather(run), StateStore(run.out))
    store = _record_all(run, todo)
    fp = dict((s, f) for s, _, f in todo)
    store.put(StudentRecord("ann", Status.PENDING, fingerprint=fp["ann"]))
    store.put(StudentRecord("ben", Status.NOT_GRADABLE, fingerprint=fp["ben"],
                            problems=["internal grader error (see the log): KeyError"]))
    assert [t[0] for t in plan.plan(run, plan.gather(run), store)[0]] == ["ann", "ben"]


def test_fingerprint_combines_files_and_settings():
    assert plan.fingerprint("files", "settings") != plan.fingerprint("files", "other")
    assert plan.fingerprint("files", "settings") != plan.fingerprint("other", "settings")
    assert len(plan.fingerprint("", "")) == 64

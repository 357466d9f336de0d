"""What a run hands the TA (lecture5.grading.report): a row for every student, the summary, the exit code."""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

from lecture5.grading import intake, report
from lecture5.grading.plan import Run
from lecture5.grading.results import ChapterResult, ChapterState, StateStore, Status, StudentRecord
from lecture5.grading.settings import GradingSettings


def _run(tmp_path: Path, **options) -> Run:
    (tmp_path / "out").mkdir(exist_ok=True)
    args = argparse.Namespace(lms=None, db=None, submissions=None, regexp=None)
    for key, value in options.items():
        setattr(args, key, value)
    return Run(args, GradingSettings(out=tmp_path / "out"), tmp_path / "course", ["01_one"])


def _rows(out: Path) -> dict[str, dict]:
    with open(out / "grades.csv", newline="", encoding="utf-8") as fh:
        return {r["student"]: r for r in csv.DictReader(fh)}


GRADED = StudentRecord("ann", Status.GRADED, 2.0, 3.0,
                       chapters={"01_one": ChapterResult(ChapterState.GRADED, 2.0, 3.0, {})})


def test_every_student_of_the_batch_has_a_row(tmp_path, capsys):
    run = _run(tmp_path)
    code = report.report(run, {"ann": None, "ben": None}, {"ann": GRADED}, interrupted=False)
    assert code == 0
    rows = _rows(run.out)
    assert (rows["ann"]["status"], rows["ann"]["score"], rows["ann"]["01_one"]) == ("graded", "2", "2")
    assert (rows["ben"]["status"], rows["ben"]["score"]) == ("pending", "")
    summary = (run.out / "summary.txt").read_text()
    assert summary.startswith("2 students: 1 graded, 1 not graded yet") and summary in capsys.readouterr().out + "\n"


def test_an_interrupted_run_says_so_and_exits_130(tmp_path, capsys):
    run = _run(tmp_path)
    assert report.report(run, {"ann": None}, {}, interrupted=True) == report.EXIT_INTERRUPTED == 130
    assert "run the same command again to resume" in capsys.readouterr().err
    assert _rows(run.out)["ann"]["problems"] == "not graded yet (the run was interrupted; rerun to resume)"


def test_export_only_writes_the_records_and_pending_rows_for_the_rest(tmp_path):
    subs = tmp_path / "subs"
    for s in ("ann", "cat"):
        (subs / s).mkdir(parents=True)
        (subs / s / "01_one.ipynb").write_text("{}")
    run = _run(tmp_path, submissions=subs, regexp=intake.DEFAULT_REGEXP)
    StateStore(run.out).put(GRADED)
    StateStore(run.out).put(StudentRecord("dan", Status.MISSING, 0.0, 3.0))  # graded earlier, no longer in subs
    assert report.export_only(run) == 0
    rows = _rows(run.out)
    assert {s: r["status"] for s, r in rows.items()} == \
        {"ann": "graded", "cat": "pending", "dan": "missing-notebooks"}
    assert rows["cat"]["problems"] == "no record: not graded by any shard yet"


def test_no_lms_file_without_lms(tmp_path):
    run = _run(tmp_path)
    report.write_lms(run, [GRADED])
    assert list(run.out.iterdir()) == []

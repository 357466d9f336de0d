"""The student record (lecture5.grading.results): per-chapter results, state files, the results table, the CSV.

State files and results-table rows written by earlier versions of the grader (before the
record became a dataclass, and before chapters became :class:`ChapterResult`) still load,
and read back the same: resuming an OUT of an earlier run must work.
"""

from __future__ import annotations

import csv
import json

import pytest

from lecture5.grading.results import (ChapterResult, ChapterState, DbStore, StateStore, Status, StudentRecord,
                                      pending_record, summary, write_csv)

# -- records written by earlier versions ---------------------------------------------

#: A state file as the grader wrote it before StudentRecord (OUT/state/<student>.json).
OLD_STATE = {
    "student": "alice", "status": "graded-with-problems", "score": 4.0, "max_score": 6.0,
    "problems": ["timeout in 03_return cell ex-return"],
    "chapters": {"03_return": {"state": "graded", "score": 1.0, "max_score": 3.0,
                               "cells": {"test-return": 0.0, "test-short": 1.0}},
                 "05_bellman": {"state": "graded", "score": 3.0, "max_score": 3.0,
                                "cells": {"test-backup": 3.0}}},
    "seconds": 12.5, "worker": 1, "fingerprint": "ab" * 32, "graded_at": "2024-05-01T10:00:00+0000"}
OLD_PENDING = {"student": "bob", "status": "pending", "score": None, "max_score": None,
               "problems": ["not graded yet"], "chapters": {}}


def test_old_state_files_load_and_write_back_the_same(tmp_path):
    (tmp_path / "state").mkdir()
    for old in (OLD_STATE, OLD_PENDING):
        (tmp_path / "state" / f"{old['student']}.json").write_text(json.dumps(old, indent=1))
    store = StateStore(tmp_path)
    records = store.all()
    assert records["alice"].status is Status.PROBLEMS and records["bob"].status is Status.PENDING
    assert records["alice"].to_dict() == OLD_STATE and records["bob"].to_dict() == OLD_PENDING
    assert not records["bob"].fresh and records["alice"].fresh
    text = (tmp_path / "state" / "alice.json").read_text()
    store.put(records["alice"])
    assert (tmp_path / "state" / "alice.json").read_text() == text
    write_csv(tmp_path / "grades.csv", list(records.values()), ["03_return", "05_bellman"])
    with open(tmp_path / "grades.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["student", "status", "score", "max_score", "problems", "03_return", "05_bellman"]
    assert rows == [
        {"student": "alice", "status": "graded-with-problems", "score": "4", "max_score": "6",
         "problems": "timeout in 03_return cell ex-return", "03_return": "1", "05_bellman": "3"},
        {"student": "bob", "status": "pending", "score": "", "max_score": "", "problems": "not graded yet",
         "03_return": "", "05_bellman": ""}]
    assert summary(list(records.values())).splitlines()[0] == \
        "2 students: 1 graded, with problems, 1 not graded yet"


def test_results_table_round_trip(tmp_path):
    db = DbStore("sqlite:///" + str(tmp_path / "gb.db"))
    try:
        db.put(StudentRecord.from_dict(OLD_STATE))
        db.put(StudentRecord("carol", Status.NOT_GRADABLE, problems=["kernel died"]))
        back = db.all()
    finally:
        db.close()
    assert back["alice"].to_dict() == OLD_STATE
    assert back["carol"].status is Status.NOT_GRADABLE and back["carol"].score is None


#: A record as the grader wrote it before ChapterResult: the worker's dicts, in its key order
#: (state, then max_score, score, cells; why and max_score for a chapter not graded).
WORKER_STATE = {
    "student": "dave", "status": "not-gradable", "score": None, "max_score": 6.0,
    "problems": ["kernel died in 05_bellman cell ex-backup (segmentation fault), so 05_bellman could not be graded"],
    "chapters": {"03_return": {"state": "graded", "max_score": 3.0, "score": 3.0,
                               "cells": {"test-return": 2.0, "test-short": 1.0}},
                 "05_bellman": {"state": "failed", "why": "kernel died in 05_bellman cell ex-backup",
                                "max_score": 3.0}},
    "seconds": 3.2, "worker": 0, "fingerprint": "cd" * 32, "graded_at": "2026-12-01T09:00:00+0000"}


def test_a_record_of_the_old_worker_resumes(tmp_path):
    (tmp_path / "state").mkdir()
    (tmp_path / "state" / "dave.json").write_text(json.dumps(WORKER_STATE, indent=1))
    rec = StateStore(tmp_path).get("dave")
    assert rec.fingerprint == "cd" * 32 and rec.fresh  # kept by the plan, not graded again
    graded, failed = rec.chapters["03_return"], rec.chapters["05_bellman"]
    assert isinstance(graded, ChapterResult) and graded.state is ChapterState.GRADED and graded.graded
    assert (graded.score, graded.max_score, graded.cells) == (3.0, 3.0, {"test-return": 2.0, "test-short": 1.0})
    assert failed.state is ChapterState.FAILED and not failed.graded and failed.score is None
    assert failed.why.startswith("kernel died") and failed.max_score == 3.0
    assert rec.to_dict() == WORKER_STATE
    StateStore(tmp_path).put(rec)
    assert json.loads((tmp_path / "state" / "dave.json").read_text()) == WORKER_STATE


# -- ChapterResult ----------------------------------------------------------------------

def test_chapter_result_keeps_the_stored_shape():
    assert ChapterResult(ChapterState.GRADED, 1.0, 3.0, {"test-return": 1.0}).to_dict() == \
        {"state": "graded", "score": 1.0, "max_score": 3.0, "cells": {"test-return": 1.0}}
    assert ChapterResult(ChapterState.MISSING, max_score=3.0, why="05_bellman.ipynb is missing").to_dict() == \
        {"state": "missing", "max_score": 3.0, "why": "05_bellman.ipynb is missing"}
    assert ChapterResult("failed", why="not a notebook").state is ChapterState.FAILED
    assert str(ChapterState.MISSING) == "missing"


def test_chapter_result_keeps_keys_it_does_not_know():
    stored = {"state": "graded", "score": 2.0, "max_score": 3.0, "cells": {}, "reviewed_by": "ta"}
    c = ChapterResult.from_dict(stored)
    assert c.extra == {"reviewed_by": "ta"} and c.to_dict() == stored


@pytest.mark.parametrize("bad", [{"score": 1.0}, {"state": "half-graded"}, ["graded"], "graded", None])
def test_a_chapter_that_is_no_chapter_result_is_refused(bad):
    with pytest.raises(ValueError):
        ChapterResult.from_dict(bad)


@pytest.mark.parametrize("chapters", [{"03_return": {"score": 1.0}}, {"03_return": {"state": "odd"}},
                                      {"03_return": "graded"}, ["03_return"]])
def test_a_state_file_with_a_broken_chapter_is_graded_again(tmp_path, chapters):
    (tmp_path / "state").mkdir()
    (tmp_path / "state" / "eve.json").write_text(json.dumps(dict(WORKER_STATE, student="eve", chapters=chapters)))
    assert StateStore(tmp_path).get("eve") is None
    assert StateStore(tmp_path).all() == {}


def test_records_built_with_dicts_hold_chapter_results():
    rec = StudentRecord("alice", Status.GRADED, 3.0, 3.0,
                        chapters={"03_return": {"state": "graded", "score": 3.0, "max_score": 3.0}})
    assert rec.chapters["03_return"] == ChapterResult(ChapterState.GRADED, 3.0, 3.0)


# -- the CSV and the summary --------------------------------------------------------------

def test_a_chapter_not_graded_is_an_empty_cell_never_a_zero(tmp_path):
    records = [
        StudentRecord("ann", Status.MISSING, 0.0, 6.0, chapters={
            "03_return": ChapterResult(ChapterState.GRADED, 0.0, 3.0, {}),
            "05_bellman": ChapterResult(ChapterState.MISSING, max_score=3.0, why="missing")}),
        StudentRecord("ben", Status.NOT_GRADABLE, None, 6.0, problems=["kernel died"], chapters={
            "03_return": ChapterResult(ChapterState.FAILED, max_score=3.0, why="kernel died"),
            "05_bellman": ChapterResult(ChapterState.GRADED, 2.5, 3.0, {})}),
        pending_record("cat", "not graded yet")]
    write_csv(tmp_path / "grades.csv", records, ["03_return", "05_bellman"])
    with open(tmp_path / "grades.csv", newline="") as fh:
        rows = {r["student"]: r for r in csv.DictReader(fh)}
    assert (rows["ann"]["score"], rows["ann"]["03_return"], rows["ann"]["05_bellman"]) == ("0", "0", "")
    assert (rows["ben"]["score"], rows["ben"]["03_return"], rows["ben"]["05_bellman"]) == ("", "", "2.5")
    assert (rows["cat"]["status"], rows["cat"]["score"], rows["cat"]["03_return"]) == ("pending", "", "")
    text = summary(records)
    assert text.splitlines()[0] == "3 students: 1 missing notebooks, 1 not gradable, 1 not graded yet"
    assert "  ben [not-gradable]: kernel died" in text.splitlines()

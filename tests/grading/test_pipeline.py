"""One grading pipeline: nbgrader on autograder/ and lecture5-grade build the same preprocessors.

Also the student record (lecture5.grading.results): state files and the results table
written before the record became a dataclass still load, and read back the same.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from traitlets.config import PyFileConfigLoader

from lecture5.course import COURSE
from lecture5.grading import pipeline
from lecture5.grading.results import DbStore, StateStore, Status, StudentRecord, summary, write_csv
from lecture5.grading.pipeline import nbgrader_config
from lecture5.grading.settings import GradingSettings

CONFIG = COURSE / "nbgrader_config.py"


def _course_config():
    """autograder/nbgrader_config.py as `nbgrader autograde` (tests/course_grading.py autograde) loads it."""
    return PyFileConfigLoader(CONFIG.name, path=str(CONFIG.parent)).load_config()


def _grader_config(root: Path, **settings):
    return nbgrader_config(CONFIG, root, "sqlite:///" + str(root / "gradebook.db"),
                           GradingSettings(**{"sandbox": True, "notebook_budget": 120, "max_output_bytes": 1000,
                                              **settings}))


def _preprocessors(c, step: str) -> list[type]:
    """The classes nbgrader itself builds from the config for ``step``."""
    from nbgrader.converters import Autograde, GenerateFeedback
    from nbgrader.coursedir import CourseDirectory

    cls = {"autograde": Autograde, "feedback": GenerateFeedback}[step]
    app = cls(coursedir=CourseDirectory(config=c), config=c)
    app.exporter = app.exporter_class(parent=app, config=app.config)  # as BaseConverter.start does
    for pp in app.autograde_preprocessors if step == "autograde" else app.preprocessors:
        app.exporter.register_preprocessor(pp)
    return [type(p) for p in app.exporter._preprocessors]


def test_course_and_grader_run_the_same_pipeline(tmp_path):
    course, grader = _course_config(), _grader_config(tmp_path / "w0")
    for c in (course, grader):
        assert c.Autograde.autograde_preprocessors == pipeline.AUTOGRADE
        assert c.GenerateFeedback.preprocessors == pipeline.FEEDBACK
        assert c.Execute.interrupt_on_timeout is True and c.OverwriteCells.add_missing_cells is True
        assert c.ClearSolutions.code_stub == {"python": "# YOUR CODE HERE\nraise NotImplementedError()"}
    for step, names in (("autograde", pipeline.AUTOGRADE), ("feedback", pipeline.FEEDBACK)):
        built = _preprocessors(course, step)
        # after whatever the exporter itself brings, the pipeline's steps in its order
        assert [t.__name__ for t in built[-len(names):]] == [name.rsplit(".", 1)[1] for name in names]
        assert built == _preprocessors(grader, step)
    from lecture5.grading.execute import GradingExecute, ScrubHiddenTests

    assert _preprocessors(course, "autograde")[0] is GradingExecute
    assert ScrubHiddenTests in _preprocessors(course, "feedback")


def test_each_points_the_pipeline_at_its_own_folder(tmp_path):
    course, root = _course_config(), tmp_path / "w0"
    grader = _grader_config(root, timeout=7)
    assert course.CourseDirectory.root == str(COURSE)
    assert course.ScrubHiddenTests.source_dir == course.GradingExecute.master_dir == str(COURSE / "source" / "lecture5")
    assert course.ScrubHiddenTests.release_dir == str(COURSE / "release" / "lecture5")
    assert course.Execute.timeout == 30
    assert grader.CourseDirectory.root == str(root)
    assert grader.CourseDirectory.course_id == "lecture5"
    assert grader.ScrubHiddenTests.source_dir == grader.GradingExecute.master_dir == str(root / "source" / "lecture5")
    assert grader.ScrubHiddenTests.release_dir == str(root / "release" / "lecture5")
    assert grader.Execute.timeout == 7 and _grader_config(root).Execute.timeout == 30
    assert grader.GradingExecute.notebook_budget == 120 and grader.GradingExecute.max_output_bytes == 1000
    assert grader.Execute.kernel_name == "lecture5-sandbox"


def test_a_course_config_with_another_pipeline_is_refused(tmp_path):
    config = tmp_path / "nbgrader_config.py"
    config.write_text("c = get_config()\n"
                      "c.Autograde.autograde_preprocessors = ['nbgrader.preprocessors.Execute']\n")
    with pytest.raises(pipeline.PipelineError, match="pipeline.configure"):
        nbgrader_config(config, tmp_path, "sqlite://", GradingSettings())
    # no course config at all: the grader sets the pipeline up itself
    bare = nbgrader_config(tmp_path / "absent.py", tmp_path, "sqlite://", GradingSettings())
    assert bare.Autograde.autograde_preprocessors == pipeline.AUTOGRADE


# -- the student record ---------------------------------------------------------------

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

"""The course build (lecture5.grading.build): OUT/course from the masters, one copy per worker."""

from __future__ import annotations

from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_notebook

from lecture5.grading import build
from lecture5.grading.settings import GradingSettings
from lecture5.notebook import ASSIGNMENT


def _master(points: int = 1) -> nbformat.NotebookNode:
    meta = {"schema_version": 3, "locked": False, "solution": True, "grade": False, "grade_id": "ex-a"}
    test = {"schema_version": 3, "locked": True, "solution": False, "grade": True, "grade_id": "test-a",
            "points": points}
    return new_notebook(cells=[
        new_code_cell("def f():\n    ### BEGIN SOLUTION\n    return 1\n    ### END SOLUTION",
                      metadata={"nbgrader": meta}),
        new_code_cell("assert f() == 1", metadata={"nbgrader": test})],
        metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})


def _course(tmp_path: Path, points: int = 1) -> Path:
    src = tmp_path / "course" / "source" / ASSIGNMENT
    src.mkdir(parents=True, exist_ok=True)
    nbformat.write(_master(points), src / "01_one.ipynb")
    (src / "notes.ipynb").write_text("{}")  # not a master: no NN_ prefix
    return tmp_path / "course"


def test_masters_are_the_numbered_notebooks(tmp_path):
    course = _course(tmp_path)
    assert [p.name for p in build.masters(course)] == ["01_one.ipynb"]
    assert build.masters(tmp_path / "nowhere") == []


def test_hash_files_sees_names_bytes_and_order(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text("x")
    b.write_text("x")
    assert build.hash_files([a]) != build.hash_files([b])          # same bytes, another name
    assert build.hash_files([a, b]) != build.hash_files([b, a])
    before = build.hash_files([a])
    a.write_text("y")
    assert build.hash_files([a]) != before


def test_the_course_hash_follows_the_masters_and_the_config(tmp_path):
    course = _course(tmp_path)
    first = build.course_hash(course)
    assert build.course_hash(course) == first
    (course / "nbgrader_config.py").write_text("c = get_config()\n")
    with_config = build.course_hash(course)
    assert with_config != first
    nbformat.write(_master(points=2), course / "source" / ASSIGNMENT / "01_one.ipynb")
    assert build.course_hash(course) != with_config


def test_build_course_releases_once_and_again_when_a_master_changes(tmp_path):
    course, out = _course(tmp_path), tmp_path / "out"
    tmpl, mhash = build.build_course(course, out, None, GradingSettings(out=out))
    assert tmpl == out / "course" and mhash == build.course_hash(course)
    released = tmpl / "release" / ASSIGNMENT / "01_one.ipynb"
    assert "BEGIN SOLUTION" not in released.read_text() and (tmpl / "gradebook.db").exists()
    assert [p.name for p in (tmpl / "source" / ASSIGNMENT).iterdir()] == ["01_one.ipynb"]
    stamp = (tmpl / "gradebook.db").stat().st_mtime_ns
    assert build.build_course(course, out, None, GradingSettings(out=out)) == (tmpl, mhash)
    assert (tmpl / "gradebook.db").stat().st_mtime_ns == stamp  # not built again
    nbformat.write(_master(points=2), course / "source" / ASSIGNMENT / "01_one.ipynb")
    _, new_hash = build.build_course(course, out, None, GradingSettings(out=out))
    assert new_hash != mhash and '"points": 2' in (tmpl / "source" / ASSIGNMENT / "01_one.ipynb").read_text()


def test_build_course_without_masters_stops(tmp_path):
    (tmp_path / "course" / "source" / ASSIGNMENT).mkdir(parents=True)
    with pytest.raises(SystemExit, match="no masters in"):
        build.build_course(tmp_path / "course", tmp_path / "out", None, GradingSettings())


def test_build_course_refuses_a_config_with_another_pipeline(tmp_path):
    course = _course(tmp_path)
    (course / "nbgrader_config.py").write_text(
        "c = get_config()\nc.Autograde.autograde_preprocessors = ['nbgrader.preprocessors.Execute']\n")
    with pytest.raises(SystemExit, match="pipeline.configure"):
        build.build_course(course, tmp_path / "out", None, GradingSettings())


def _template(tmp_path: Path) -> Path:
    tmpl = tmp_path / "out" / "course"
    for step in ("source", "release"):
        (tmpl / step / ASSIGNMENT).mkdir(parents=True)
        (tmpl / step / ASSIGNMENT / "01_one.ipynb").write_text(step)
    (tmpl / "gradebook.db").write_text("gradebook")
    return tmpl


def test_worker_course_is_a_copy_with_its_own_gradebook(tmp_path):
    tmpl, out = _template(tmp_path), tmp_path / "out"
    root, db = build.worker_course(tmpl, out, 2, "h1", None)
    assert root == out / "work" / "w2" and db == "sqlite:///" + str((root / "gradebook.db").resolve())
    assert (root / "release" / ASSIGNMENT / "01_one.ipynb").read_text() == "release"
    assert (root / "gradebook.db").read_text() == "gradebook"
    (root / "left-over").write_text("x")
    assert build.worker_course(tmpl, out, 2, "h1", None)[0] == root and (root / "left-over").exists()  # kept
    build.worker_course(tmpl, out, 2, "h2", None)                                   # new masters: made anew
    assert not (root / "left-over").exists()


def test_worker_course_with_a_shared_gradebook_copies_none(tmp_path):
    tmpl, out = _template(tmp_path), tmp_path / "out"
    root, db = build.worker_course(tmpl, out, 0, "h", "postgresql://grader@db/lecture5")
    assert db == "postgresql://grader@db/lecture5" and not (root / "gradebook.db").exists()


def test_remove_work_removes_the_folders_then_work(tmp_path):
    for name in ("w0", "w1", "probe"):
        (tmp_path / "work" / name).mkdir(parents=True)
    build.remove_work(tmp_path, ["w0", "probe"])
    assert sorted(p.name for p in (tmp_path / "work").iterdir()) == ["w1"]
    build.remove_work(tmp_path, ["w1"])
    assert not (tmp_path / "work").exists()
    build.remove_work(tmp_path, ["w1"])  # nothing there: no error

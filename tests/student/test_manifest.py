"""The chapter manifest: from the masters, from a student copy's ``release.json``, or from
``notebooks/``; and the chapters a caller gives instead."""

from __future__ import annotations

import json
import shutil

import pytest

from lecture5 import notebook
from lecture5.student import manifest


def test_the_course_has_its_chapters_in_lecture_order_with_their_grade_ids():
    chapters = manifest.chapters()
    files = [c["file"] for c in chapters]
    assert files == sorted(files) and len(files) >= 10
    assert files == [p.name for p in manifest.chapter_paths(manifest.NOTEBOOKS)]
    for c in chapters:
        assert c["grade_ids"] == notebook.grade_ids(notebook.load(manifest.NOTEBOOKS / c["file"])), c["file"]
        assert len(set(c["grade_ids"])) == len(c["grade_ids"]), f"{c['file']}: a grade id twice"
    assert "test-return" in chapters[3]["grade_ids"]


def test_a_student_copy_reads_its_release_json(tmp_path, monkeypatch):
    listed = [{"file": "00_a.ipynb", "grade_ids": ["ex-a"]}, {"file": "01_b.ipynb", "grade_ids": []}]
    (tmp_path / "release.json").write_text(json.dumps({"assignment": "lecture5", "chapters": listed}))
    monkeypatch.setattr(manifest, "SOURCE", tmp_path / "no-masters")
    monkeypatch.setattr(manifest, "MANIFEST", tmp_path / "release.json")
    assert manifest.chapters() == listed


def test_without_masters_or_manifest_the_notebooks_say_it(tmp_path, monkeypatch):
    for name in ("03_return.ipynb", "05_bellman.ipynb"):
        shutil.copy(manifest.NOTEBOOKS / name, tmp_path / name)
    (tmp_path / "scratch.ipynb").write_text("{}")   # not NN_name: not a chapter
    monkeypatch.setattr(manifest, "SOURCE", tmp_path / "no-masters")
    monkeypatch.setattr(manifest, "MANIFEST", tmp_path / "no-release.json")
    monkeypatch.setattr(manifest, "NOTEBOOKS", tmp_path)
    got = manifest.chapters()
    assert [c["file"] for c in got] == ["03_return.ipynb", "05_bellman.ipynb"]
    assert "test-return" in got[0]["grade_ids"] and "test-return" not in got[1]["grade_ids"]


def test_chapter_paths_are_the_nn_name_notebooks_sorted(tmp_path):
    for name in ("10_z.ipynb", "02_b.ipynb", "2_c.ipynb", "02_b.txt", "ab_c.ipynb", "00_a.ipynb"):
        (tmp_path / name).write_text("{}")
    assert [p.name for p in manifest.chapter_paths(tmp_path)] == ["00_a.ipynb", "02_b.ipynb", "10_z.ipynb"]


@pytest.mark.parametrize("given, specs", [
    (["03_return.ipynb"], [{"file": "03_return.ipynb", "grade_ids": []}]),
    (["03_return"], [{"file": "03_return.ipynb", "grade_ids": []}]),
    (["some/folder/03_return.ipynb"], [{"file": "03_return.ipynb", "grade_ids": []}]),
    ([{"file": "03_return.ipynb", "grade_ids": ("a", "b")}], [{"file": "03_return.ipynb", "grade_ids": ["a", "b"]}]),
    ([{"file": "03_return.ipynb"}], [{"file": "03_return.ipynb", "grade_ids": []}]),
    ([], []),
])
def test_chapter_specs(given, specs):
    assert manifest.chapter_specs(given) == specs


def test_chapter_specs_default_to_the_course():
    assert manifest.chapter_specs() == manifest.chapters()

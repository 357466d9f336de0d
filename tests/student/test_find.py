"""The one chapter matcher (exact name, then content, then name), the hand-in's discovery of a
folder's chapters, and the grader's intake agreeing with both on the same files."""

from __future__ import annotations

import os
import shutil

import pytest

from lecture5 import notebook
from lecture5.grading import intake
from lecture5.student import find, manifest

CHAPTERS = {"03_return.ipynb": ["ex-return", "test-return", "test-short"],
            "04_values.ipynb": ["ex-values", "test-values"],
            "05_bellman.ipynb": ["ex-backup", "test-backup", "ex-eval"]}


def nb(*ids):
    """A notebook whose code cells carry ``ids``."""
    return {"cells": [{"cell_type": "code", "source": "", "metadata": {"nbgrader": {"grade_id": i}}}
                      for i in ids]}


# -- holder: rules 2 and 3 for one file -------------------------------------------------

@pytest.mark.parametrize("name, content, held", [
    ("04_values-Copy1.ipynb", nb("ex-return", "test-return"), ("03_return.ipynb", find.CONTENT)),
    ("my homework.ipynb", nb("ex-backup"), ("05_bellman.ipynb", find.CONTENT)),
    ("mixed.ipynb", nb("ex-return", "ex-values", "test-values"), ("04_values.ipynb", find.CONTENT)),  # most ids
    ("03_return (1).ipynb", None, ("03_return.ipynb", find.NAME)),            # unreadable: its name
    ("Copy of 03_return.ipynb", nb(), ("03_return.ipynb", find.NAME)),        # no ids: its name
    ("03_return (1).ipynb", nb("ex-return", "ex-values"), ("03_return.ipynb", find.NAME)),  # a tie: its name
    ("tie.ipynb", nb("ex-return", "ex-values"), (None, None)),                # a tie, no name
    ("notes.ipynb", nb("ex-other"), (None, None)),
    ("03_RETURN.ipynb", None, (None, None)),                                   # names are case-sensitive
])
def test_holder(name, content, held):
    assert find.holder(name, content, CHAPTERS) == held


def test_holder_takes_the_longest_chapter_name_in_a_file_name():
    chapters = {"05_bellman.ipynb": [], "05_bellman_lab.ipynb": []}
    assert find.holder("05_bellman_lab (1).ipynb", None, chapters) == ("05_bellman_lab.ipynb", find.NAME)
    assert find.holder("05_bellman (1).ipynb", None, chapters) == ("05_bellman.ipynb", find.NAME)


# -- match_chapters ---------------------------------------------------------------------

def test_content_beats_name_and_exact_name_beats_content():
    m = find.match_chapters({"04_values-Copy1.ipynb": nb("ex-return"), "05_bellman.ipynb": nb("ex-values")},
                            CHAPTERS)
    assert m.use == {"03_return.ipynb": "04_values-Copy1.ipynb", "05_bellman.ipynb": "05_bellman.ipynb"}
    assert m.how == {"03_return.ipynb": find.CONTENT, "05_bellman.ipynb": find.EXACT}
    assert m.renamed == {"03_return.ipynb": "04_values-Copy1.ipynb"}
    assert m.missing == ["04_values.ipynb"] and m.extra == []


def test_copies_of_a_chapter_that_has_its_file_are_copies_never_another_chapter():
    """The old intake graded a stale copy of chapter 3 named 04_values-Copy1 as chapter 4."""
    m = find.match_chapters({"03_return.ipynb": nb("ex-return"), "04_values-Copy1.ipynb": nb("ex-return")},
                            CHAPTERS)
    assert m.use == {"03_return.ipynb": "03_return.ipynb"} and m.missing == ["04_values.ipynb", "05_bellman.ipynb"]
    assert m.copies["03_return.ipynb"] == ["04_values-Copy1.ipynb"] and m.copies["04_values.ipynb"] == []


def test_without_its_file_a_chapter_takes_content_matches_first_then_the_callers_order():
    files = {"03_return (2).ipynb": None, "b.ipynb": nb("ex-return"), "a.ipynb": nb("ex-return")}
    m = find.match_chapters(files, CHAPTERS)
    assert m.use["03_return.ipynb"] == "b.ipynb" and m.how["03_return.ipynb"] == find.CONTENT
    assert m.copies["03_return.ipynb"] == ["a.ipynb", "03_return (2).ipynb"]
    m = find.match_chapters(dict(reversed(list(files.items()))), CHAPTERS)
    assert m.use["03_return.ipynb"] == "a.ipynb"


def test_an_unreadable_exact_file_still_stands_for_its_chapter():
    m = find.match_chapters({"05_bellman.ipynb": None, "copy.ipynb": nb("ex-backup")}, CHAPTERS)
    assert m.use["05_bellman.ipynb"] == "05_bellman.ipynb" and m.copies["05_bellman.ipynb"] == ["copy.ipynb"]


def test_files_that_hold_no_chapter_are_extras_in_the_callers_order():
    m = find.match_chapters({"z.ipynb": None, "notes.txt": None, "a.ipynb": nb("nothing")}, CHAPTERS)
    assert m.extra == ["z.ipynb", "notes.txt", "a.ipynb"] and m.use == {}
    assert m.missing == list(CHAPTERS)


# -- find_chapters: a folder ------------------------------------------------------------

def _touch(path, seconds):
    os.utime(path, (seconds, seconds))


def test_renamed_missing_and_extra_copies_are_named(tmp_path, chapter):
    chapter(tmp_path / "Copy of 01_one.ipynb", ["x1 = 1"], prefix="one")
    chapter(tmp_path / "02_two.ipynb", ["x1 = 1"], prefix="two")
    chapter(tmp_path / "02_two (1).ipynb", ["x1 = 2"], prefix="two")
    specs = manifest.chapter_specs([{"file": "01_one.ipynb", "grade_ids": ["one-1"]}, "02_two.ipynb",
                                    "03_three.ipynb"])
    found = find.find_chapters(tmp_path, specs)
    assert found.paths == {"01_one.ipynb": tmp_path / "Copy of 01_one.ipynb", "02_two.ipynb": tmp_path / "02_two.ipynb"}
    assert found.renamed == {"01_one.ipynb": "Copy of 01_one.ipynb"}
    one, two, three = found.warnings
    assert one.startswith("01_one.ipynb is missing, but 'Copy of 01_one.ipynb' holds chapter 01_one")
    assert two.startswith("'02_two (1).ipynb' also holds chapter 02_two: not handed in; only 02_two.ipynb is")
    assert three.startswith(f"03_three.ipynb is missing from {tmp_path}")


def test_of_several_copies_the_newest_is_handed_in_and_the_others_named(tmp_path, chapter):
    old = chapter(tmp_path / "03_return (1).ipynb", ["x1 = 1"])
    new = chapter(tmp_path / "03_return (2).ipynb", ["x1 = 1"])
    _touch(old, 1_000_000)
    _touch(new, 2_000_000)
    found = find.find_chapters(tmp_path, manifest.chapter_specs(["03_return.ipynb"]))
    assert found.paths == {"03_return.ipynb": new}
    assert "'03_return (1).ipynb' holds it too, and is not handed in" in found.warnings[0]
    _touch(old, 3_000_000)
    assert find.find_chapters(tmp_path, manifest.chapter_specs(["03_return.ipynb"])).paths == {"03_return.ipynb": old}


def test_a_folder_where_everything_is_in_place_has_no_warning(tmp_path, chapter):
    for name in ("01_one.ipynb", "02_two.ipynb"):
        chapter(tmp_path / name, ["x1 = 1"])
    (tmp_path / "scratch.ipynb").write_text("{ not json")   # a notebook of the student's own
    found = find.find_chapters(tmp_path, manifest.chapter_specs(["01_one.ipynb", "02_two.ipynb"]))
    assert found.warnings == [] and found.renamed == {} and len(found.paths) == 2


def test_notebook_folder(tmp_path, monkeypatch):
    assert find.notebook_folder(tmp_path) == tmp_path.resolve()
    with pytest.raises(ValueError, match="is not a folder"):
        find.notebook_folder(tmp_path / "nope")
    session = tmp_path / "sub" / "10_cheat_sheet.ipynb"
    session.parent.mkdir()
    session.write_text("{}")
    monkeypatch.setenv("JPY_SESSION_NAME", str(session))
    assert find.notebook_folder() == session.parent.resolve()
    monkeypatch.delenv("JPY_SESSION_NAME")
    monkeypatch.chdir(tmp_path)
    assert find.notebook_folder() == tmp_path.resolve()


# -- the hand-in and the grader agree ---------------------------------------------------

@pytest.mark.parametrize("stale_copy_of_3", [False, True])
def test_hand_in_and_intake_see_the_same_chapter_in_a_misnamed_copy(tmp_path, stale_copy_of_3):
    """``04_values-Copy1.ipynb`` holding chapter 3: the student's table and the grade both say
    chapter 3 (or, next to a real ``03_return.ipynb``, a copy of it, and never chapter 4)."""
    shutil.copy(manifest.NOTEBOOKS / "03_return.ipynb", tmp_path / "04_values-Copy1.ipynb")
    shutil.copy(manifest.NOTEBOOKS / "05_bellman.ipynb", tmp_path / "05_bellman.ipynb")
    if stale_copy_of_3:
        shutil.copy(manifest.NOTEBOOKS / "03_return.ipynb", tmp_path / "03_return.ipynb")
    found = find.find_chapters(tmp_path, manifest.chapters())
    released = {p.stem: notebook.load(p) for p in manifest.chapter_paths(manifest.NOTEBOOKS)}
    sub = intake.Submission("alice", {p.name: p.read_bytes() for p in tmp_path.iterdir()})
    plan = intake.plan_student(sub, released)
    handed_in = {ch: path.name for ch, path in found.paths.items()}
    graded = {f"{stem}.ipynb": name for stem, (name, _) in plan.use.items()}
    assert handed_in == graded
    assert "04_values.ipynb" not in graded and "04_values" in plan.missing
    if stale_copy_of_3:
        assert graded["03_return.ipynb"] == "03_return.ipynb" and found.renamed == {} == plan.renamed
        assert any("'04_values-Copy1.ipynb' also holds chapter 03_return" in w for w in found.warnings)
        assert "extra file '04_values-Copy1.ipynb' ignored (another copy of 03_return; " \
               "'03_return.ipynb' stands for it)" in plan.notes
    else:
        assert graded["03_return.ipynb"] == "04_values-Copy1.ipynb"
        assert found.renamed == {"03_return.ipynb": "04_values-Copy1.ipynb"}
        assert plan.renamed == {"03_return": "04_values-Copy1.ipynb"}
        assert "03_return was submitted as '04_values-Copy1.ipynb', graded as 03_return.ipynb" in plan.notes

"""The self-checks run again: how each exercise's state is read, what a timeout, a dead kernel
or a broken file does (the rest still runs), and that a hidden-test region is never run."""

from __future__ import annotations

import os
import tempfile

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell

from lecture5.student import run as R
from lecture5.student.table import NOT_TRIED, NOT_YET, PASSED

# -- the pure parts ---------------------------------------------------------------------


@pytest.mark.parametrize("ran, check, answer, state, note", [
    (True, [], [], PASSED, ""),
    (True, ["CheckFailed"], [], NOT_YET, ""),                      # a hint is no crash
    (True, ["AssertionError"], [], NOT_YET, ""),
    (True, ["NotImplementedError"], [], NOT_TRIED, ""),            # require(None)
    (True, ["NameError"], ["NotImplementedError"], NOT_TRIED, ""),  # the blank stub above it
    (True, [], ["NotImplementedError"], NOT_TRIED, ""),
    (True, ["TypeError"], [], NOT_YET, "the check raised TypeError"),
    (True, ["KeyboardInterrupt"], [], NOT_YET, "stopped after 3 s (an endless loop?)"),
    (True, ["NameError"], ["KeyboardInterrupt"], NOT_YET, "the answer cell was stopped after 3 s (an endless loop?)"),
    (False, [], [], NOT_YET, "not run (see the problem above)"),   # the kernel died before it
    (False, ["CheckFailed"], [], NOT_YET, ""),
])
def test_state_of(ran, check, answer, state, note):
    assert R.state_of(ran, check, answer, 3) == (state, note)


def test_exercises_are_labelled_by_their_headings_and_numbered_in_parts(build):
    nb = build.notebook([
        new_markdown_cell("# Chapter 3"),
        *build.exercise(1, "x1 = None", "check(x1)", points=2),
        new_code_cell("check_again(x1)", metadata=build.meta("test-ex-1b", grade=True, points=1)),
        new_markdown_cell("**Question 3 (1 point).** Which? and **Prediction 3.0 (1 point)** before it"),
        new_code_cell("q = None", metadata=build.meta("q-3", solution=True)),
        new_code_cell("check(q)", metadata=build.meta("test-q-3", grade=True, points=1)),
        new_code_cell("plain()", metadata=build.meta("", grade=True, points=0)),
    ])
    got = [(i, answers, e.label, e.grade_id, e.points) for i, answers, e in R.exercises(nb)]
    assert got == [(3, [2], "Exercise 1.1 (2 points)", "test-ex-1", 2.0),
                   (4, [], "Exercise 1.1 (2 points) (part 2)", "test-ex-1b", 1.0),
                   (7, [6], "Prediction 3.0 (1 point)", "test-q-3", 1.0),   # the last heading of a cell
                   (8, [], "Prediction 3.0 (1 point) (part 2)", "#8", 0.0)]


def test_a_check_without_a_heading_is_named_by_its_grade_id(build):
    nb = build.notebook([new_code_cell("check()", metadata=build.meta("test-lonely", grade=True, points=1))])
    assert [e.label for _, _, e in R.exercises(nb)] == ["test-lonely"]


def test_visible_drops_hidden_regions_only():
    source = "check(x)\n### BEGIN HIDDEN TESTS\nassert x == 2\n### END HIDDEN TESTS\nprint('done')"
    assert R.visible(source) == "check(x)\nprint('done')"
    assert R.visible("check(x)\n# BEGIN SOLUTION is only a comment here") == "check(x)\n# BEGIN SOLUTION is only a comment here"


def test_kernel_env_switches_off_a_nested_hand_in_and_the_simulations(monkeypatch):
    monkeypatch.delenv("NBGRADER_EXECUTION", raising=False)
    env = R.kernel_env()
    assert env[R.RUNNING] == "1" and env["NBGRADER_EXECUTION"] == "validate"
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    assert R.kernel_env()["NBGRADER_EXECUTION"] == "autograde"


# -- in fresh kernels -------------------------------------------------------------------

def test_passed_not_yet_and_not_tried_are_read_from_the_check_cells(tmp_path, chapter):
    chapter(tmp_path / "01_one.ipynb", ["x1 = 1", "x2 = 5", "x3 = None\nraise NotImplementedError()",
                                        "x4 = None", "x4 = undefined_name"])
    progress = R.check_progress(tmp_path, chapters=["01_one.ipynb"], progress_bar=False)
    ex = progress.chapters[0].exercises
    assert [(e.label, e.state) for e in ex] == [
        ("Exercise 1.1 (1 point)", PASSED), ("Exercise 1.2 (1 point)", NOT_YET),
        ("Exercise 1.3 (1 point)", NOT_TRIED), ("Exercise 1.4 (1 point)", NOT_TRIED),
        ("Exercise 1.5 (1 point)", NOT_YET)]
    assert ex[4].note == "the check raised NameError" and ex[1].note == ""  # a hint is no crash
    assert (progress.count(PASSED), progress.count(NOT_YET), progress.count(NOT_TRIED)) == (1, 2, 2)


def test_a_timeout_or_a_dead_kernel_stops_one_cell_or_one_notebook_never_the_others(tmp_path, chapter, build):
    chapter(tmp_path / "01_loop.ipynb", ["while True:\n    pass", "x2 = 2"])
    chapter(tmp_path / "02_dies.ipynb", ["x1 = 1", "import os\nos._exit(1)", "x3 = 3"])
    nbformat.write(build.notebook([new_code_cell("x = 1")]), tmp_path / "03_ok.ipynb")
    (tmp_path / "04_broken.ipynb").write_text("{ not json")
    chapters = ["01_loop.ipynb", "02_dies.ipynb", "03_ok.ipynb", "04_broken.ipynb", "05_absent.ipynb"]
    progress = R.check_progress(tmp_path, chapters=chapters, timeout=3, progress_bar=False)
    loop, dies, ok, broken, absent = progress.chapters
    assert [e.state for e in loop.exercises] == [NOT_YET, PASSED]  # the cell after the loop ran
    assert "stopped after 3 s" in loop.exercises[0].note
    assert dies.exercises[0].state == PASSED and "kernel died" in dies.problem
    assert [e.state for e in dies.exercises[1:]] == [NOT_YET, NOT_YET]
    assert dies.exercises[1].note == "not run (see the problem above)"
    assert ok.exercises == [] and not ok.problem
    assert broken.path == tmp_path / "04_broken.ipynb" and broken.exercises == []
    assert broken.problem == "04_broken.ipynb is not a notebook (invalid JSON)"
    assert "04_broken.ipynb is not a notebook (invalid JSON): it is handed in as it is, but cannot be graded" \
        in progress.warnings
    assert absent.path is None and absent.problem == "missing"


def test_hidden_test_regions_are_never_run(tmp_path, build):
    leaky = ("assert x1 == 1\n### BEGIN HIDDEN TESTS\nraise RuntimeError('hidden test ran')\n"
             "### END HIDDEN TESTS")
    cells = [new_code_cell("x1 = 1", metadata=build.meta("ex-1", solution=True)),
             new_code_cell(leaky, metadata=build.meta("test-1", grade=True, locked=True, points=1))]
    nbformat.write(build.notebook(cells), tmp_path / "01_master.ipynb")
    progress = R.check_progress(tmp_path, chapters=["01_master.ipynb"], progress_bar=False)
    assert (progress.chapters[0].problem, [e.state for e in progress.chapters[0].exercises]) == ("", [PASSED])
    assert "hidden test ran" not in progress.table()


def test_a_chapters_own_hand_in_cell_does_nothing_inside_the_run(tmp_path, chapter, clean_env):
    chapter(tmp_path / "01_one.ipynb", ["x1 = 1"],
            extra=[new_code_cell("import lecture5 as l5\nprint(l5.handin(name='inner'))")])
    progress = R.check_progress(tmp_path, chapters=["01_one.ipynb"], progress_bar=False)
    assert (progress.chapters[0].problem, [e.state for e in progress.chapters[0].exercises]) == ("", [PASSED])
    assert not list(tmp_path.glob("*.zip"))


def test_kernels_talk_over_ipc_sockets_in_a_folder_of_their_own_on_posix(tmp_path):
    """No TCP port to race for (two kernels starting at once could pick the same one), and the
    sockets' path stays short (a Unix socket's path has at most 104-108 bytes)."""
    config = R.kernel_config(str(tmp_path))
    assert config.KernelManager.transport == "ipc"
    assert config.KernelManager.ip == str(tmp_path / "k")
    assert config.KernelManager.connection_file == str(tmp_path / "kernel.json")
    assert "transport" not in R.kernel_config(None).KernelManager  # Windows: Jupyter's TCP


@pytest.mark.skipif(os.name != "posix", reason="ipc sockets are POSIX only")
def test_a_run_uses_ipc_sockets_and_removes_their_folder(tmp_path, chapter, monkeypatch):
    chapter(tmp_path / "01_one.ipynb", ["x1 = 1"],
            extra=[new_code_cell("import json, os\nfrom ipykernel.connect import get_connection_file\n"
                                 "print(json.load(open(get_connection_file()))['transport'])")])
    sockets = tmp_path / "tmp"
    sockets.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(sockets))
    seen = []
    monkeypatch.setattr(R, "_execute", _spying(R._execute, seen))
    progress = R.check_progress(tmp_path, chapters=["01_one.ipynb"], progress_bar=False)
    assert [e.state for e in progress.chapters[0].exercises] == [PASSED]
    assert seen == ["ipc"] and not list(sockets.iterdir())


def _spying(execute, seen):
    def run(node, ch, *args, **kwargs):
        execute(node, ch, *args, **kwargs)
        seen.extend(o.get("text", "").strip() for o in node.cells[-1].outputs if o.get("name") == "stdout")
    return run


def test_a_course_without_chapters_is_refused(tmp_path):
    with pytest.raises(ValueError, match="lists no chapter notebooks"):
        R.check_progress(tmp_path, chapters=[], progress_bar=False)

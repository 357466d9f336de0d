"""``l5.handin()`` on small notebooks of its own: how each exercise's state is read, what a
timeout, a dead kernel or a broken file does (the rest still runs), names, the download link,
and that a hidden-test region is never run.
"""

from __future__ import annotations

import copy
import importlib
import io
import os
import subprocess
import sys
import zipfile
from contextlib import redirect_stdout
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

import lecture5 as l5

H = importlib.import_module("lecture5.handin")  # the module: `l5.handin` is the function

KERNEL = {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}}


def _meta(grade_id, **flags):
    return {"nbgrader": {"grade_id": grade_id, "schema_version": 3, "locked": False, "solution": False,
                         "grade": False, **flags}}


def _exercise(n, answer, check, points=1):
    return [new_markdown_cell(f"**Exercise 1.{n} ({points} point{'s' if points != 1 else ''}).** Do it."),
            new_code_cell(answer, metadata=_meta(f"ex-{n}", solution=True)),
            new_code_cell(check, metadata=_meta(f"test-{n}", grade=True, locked=True, points=points))]


CHECK = ("from lecture5.checks import fail, passed, require\n"
         "require(x{n}, 'x{n}')\n"
         "if x{n} != {n}:\n    fail('Exercise 1.{n}', 'look again')\n"
         "passed('Exercise 1.{n}')")


def _notebook(path, answers, extra=()):
    cells = [new_markdown_cell("# Chapter 1 · test"), new_code_cell("import math")]
    for n, answer in enumerate(answers, 1):
        cells += _exercise(n, answer, CHECK.format(n=n))
    cells += list(extra)
    nbformat.write(new_notebook(cells=cells, metadata=KERNEL), path)
    return path


def _quiet(fn, *a, **kw):
    out = io.StringIO()
    with redirect_stdout(out):
        result = fn(*a, **kw)
    return result, out.getvalue()


def test_passed_not_yet_and_not_tried_are_read_from_the_check_cells(tmp_path):
    _notebook(tmp_path / "01_one.ipynb", ["x1 = 1", "x2 = 5", "x3 = None\nraise NotImplementedError()",
                                          "x4 = None", "x4 = undefined_name"])
    progress = H.check_progress(tmp_path, chapters=["01_one.ipynb"], progress_bar=False)
    ex = progress.chapters[0].exercises
    assert [(e.label, e.state) for e in ex] == [
        ("Exercise 1.1 (1 point)", H.PASSED), ("Exercise 1.2 (1 point)", H.NOT_YET),
        ("Exercise 1.3 (1 point)", H.NOT_TRIED), ("Exercise 1.4 (1 point)", H.NOT_TRIED),
        ("Exercise 1.5 (1 point)", H.NOT_YET)]
    assert ex[4].note == "the check raised NameError" and ex[1].note == ""  # a hint is no crash
    assert (progress.count(H.PASSED), progress.count(H.NOT_YET), progress.count(H.NOT_TRIED)) == (1, 2, 2)


def test_a_timeout_or_a_dead_kernel_stops_one_cell_or_one_notebook_never_the_hand_in(tmp_path):
    _notebook(tmp_path / "01_loop.ipynb", ["while True:\n    pass", "x2 = 2"])
    _notebook(tmp_path / "02_dies.ipynb", ["x1 = 1", "import os\nos._exit(1)", "x3 = 3"])
    nbformat.write(new_notebook(cells=[new_code_cell("x = 1")], metadata=KERNEL), tmp_path / "03_ok.ipynb")
    (tmp_path / "04_broken.ipynb").write_text("{ not json")
    chapters = ["01_loop.ipynb", "02_dies.ipynb", "03_ok.ipynb", "04_broken.ipynb"]
    zip_path, text = _quiet(l5.handin, tmp_path, name="tester", chapters=chapters, timeout=3,
                            progress_bar=False)
    progress = H.check_progress(tmp_path, chapters=chapters, timeout=3, progress_bar=False)
    loop, dies, ok, broken = progress.chapters
    assert [e.state for e in loop.exercises] == [H.NOT_YET, H.PASSED]  # the cell after the loop ran
    assert "stopped after 3 s" in loop.exercises[0].note
    assert dies.exercises[0].state == H.PASSED and "kernel died" in dies.problem
    assert [e.state for e in dies.exercises[1:]] == [H.NOT_YET, H.NOT_YET]
    assert ok.exercises == [] and not ok.problem
    assert "cannot be read" in broken.problem and "04_broken.ipynb cannot be read" in text
    with zipfile.ZipFile(zip_path) as zf:  # every file is handed in, the broken one too, as it is
        assert sorted(zf.namelist()) == sorted(chapters)
        assert zf.read("04_broken.ipynb") == b"{ not json"


def test_hidden_test_regions_are_never_run(tmp_path):
    hidden = new_code_cell("x1 = 1")
    leaky = ("assert x1 == 1\n### BEGIN HIDDEN TESTS\nraise RuntimeError('hidden test ran')\n"
             "### END HIDDEN TESTS")
    cells = [new_code_cell("x1 = 1", metadata=_meta("ex-1", solution=True)),
             new_code_cell(leaky, metadata=_meta("test-1", grade=True, locked=True, points=1))]
    nbformat.write(new_notebook(cells=cells, metadata=KERNEL), tmp_path / "01_master.ipynb")
    del hidden
    progress = H.check_progress(tmp_path, chapters=["01_master.ipynb"], progress_bar=False)
    assert [e.state for e in progress.chapters[0].exercises] == [H.PASSED]
    assert "hidden test ran" not in progress.table()


def test_renamed_missing_and_extra_copies_are_named(tmp_path):
    _notebook(tmp_path / "Copy of 01_one.ipynb", ["x1 = 1"])
    _notebook(tmp_path / "02_two.ipynb", ["x1 = 1"])
    _notebook(tmp_path / "02_two (1).ipynb", ["x1 = 2"])
    chapters = [{"file": "01_one.ipynb", "grade_ids": ["ex-1"]}, "02_two.ipynb", "03_three.ipynb"]
    zip_path, text = _quiet(l5.handin, tmp_path, name="tester", chapters=chapters, progress_bar=False)
    assert "01_one.ipynb is missing, but 'Copy of 01_one.ipynb' holds chapter 01_one" in text
    assert "'02_two (1).ipynb' also holds chapter 02_two: not handed in" in text
    assert "03_three.ipynb is missing from" in text and "03_three.ipynb   MISSING" in text
    with zipfile.ZipFile(zip_path) as zf:
        assert sorted(zf.namelist()) == ["02_two.ipynb", "Copy of 01_one.ipynb"]


def test_names_the_zip_and_refuses_anonymous_ones(tmp_path, monkeypatch):
    _notebook(tmp_path / "01_one.ipynb", ["x1 = 1"])
    zip_path, _ = _quiet(l5.handin, tmp_path, name="Zoë O'Brien", chapters=["01_one.ipynb"], progress_bar=False)
    assert zip_path.name == "lecture5-handin-Zoe-O-Brien.zip" and H.handin_student(zip_path.name) == "Zoe-O-Brien"
    monkeypatch.setenv("BINDER_LAUNCH_HOST", "https://mybinder.org/")
    with pytest.raises(ValueError, match="handin needs your name"):
        _quiet(l5.handin, tmp_path, chapters=["01_one.ipynb"])
    with pytest.raises(ValueError, match="is not a folder"):
        l5.handin(tmp_path / "nope", name="x")
    with pytest.raises(FileNotFoundError, match="no chapter notebook"):
        _quiet(l5.handin, tmp_path, name="x", chapters=["09_other.ipynb"], progress_bar=False)


def test_a_second_hand_in_replaces_the_zip_whole(tmp_path):
    _notebook(tmp_path / "01_one.ipynb", ["x1 = None"])
    first, _ = _quiet(l5.handin, tmp_path, name="t", chapters=["01_one.ipynb"], progress_bar=False)
    _notebook(tmp_path / "01_one.ipynb", ["x1 = 1"])
    second, _ = _quiet(l5.handin, tmp_path, name="t", chapters=["01_one.ipynb"], progress_bar=False)
    assert first == second
    with zipfile.ZipFile(second) as zf:
        assert zf.read("01_one.ipynb") == (tmp_path / "01_one.ipynb").read_bytes()
    assert [p.name for p in tmp_path.iterdir() if p.suffix != ".ipynb"] == [second.name]  # no temp files


def test_in_a_notebook_it_offers_a_download_link_and_its_own_cell_does_nothing_inside(tmp_path):
    _notebook(tmp_path / "01_one.ipynb", ["x1 = 1"],
              extra=[new_code_cell("import lecture5 as l5\nl5.handin(name='inner')")])  # the chapter's own cell
    driver = new_notebook(cells=[new_code_cell(
        "import lecture5 as l5\n"
        "p = l5.handin(name='alice', chapters=['01_one.ipynb'], progress_bar=False)\nprint(p and p.name)")],
        metadata=KERNEL)
    from nbclient import NotebookClient

    env = {k: v for k, v in os.environ.items() if k not in ("NBGRADER_EXECUTION", H.RUNNING, "JPY_SESSION_NAME")}
    headless = copy.deepcopy(driver)  # as nbval or a script runs it: no hand-in, no error
    NotebookClient(headless, timeout=120, resources={"metadata": {"path": str(tmp_path)}}).execute(env=env)
    assert "does nothing" in headless.cells[0].outputs[0]["text"]
    assert not list(tmp_path.glob("*.zip"))
    env["JPY_SESSION_NAME"] = str(tmp_path / "driver.ipynb")  # what jupyter_server sets for its kernels
    NotebookClient(driver, timeout=120, resources={"metadata": {"path": str(tmp_path)}}).execute(env=env)
    outputs = driver.cells[0].outputs
    html = [o["data"]["text/html"] for o in outputs if o.get("output_type") == "display_data"]
    assert len(html) == 1 and 'href="lecture5-handin-alice.zip"' in html[0] and "download=" in html[0]
    assert not (tmp_path / "lecture5-handin-inner.zip").exists()  # no hand-in inside the hand-in


def test_run_py_handin_from_a_terminal(tmp_path):
    _notebook(tmp_path / "00_hallway.ipynb", ["x1 = 1"])
    proc = subprocess.run([sys.executable, "-m", "lecture5.handin", str(tmp_path), "--name", "bob"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "Save every notebook first" in proc.stdout and (tmp_path / "lecture5-handin-bob.zip").exists()
    assert "00_hallway.ipynb   saved" in proc.stdout and "is missing from" in proc.stdout  # the other chapters
    proc = subprocess.run([sys.executable, "-m", "lecture5.handin", str(tmp_path / "nope"), "--name", "b"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "is not a folder" in proc.stderr


def test_in_a_notebook_without_a_name_it_shows_a_form_and_hands_in_on_the_button(tmp_path, monkeypatch, capsys):
    """Run All on the last chapter never starts a hand-in: the cell shows a login field and a
    button; an empty login gets a message, a typed one hands in the folder under that name."""
    _notebook(tmp_path / "01_one.ipynb", ["x1 = 1"])
    monkeypatch.setattr(H, "_in_kernel", lambda: True)
    monkeypatch.setattr(H, "_offer_download", lambda path: print(f"link to {path.name}"))
    monkeypatch.setenv("BINDER_LAUNCH_HOST", "https://mybinder.org/")   # no login to guess
    shown, real_form = [], H._form
    monkeypatch.setattr(H, "_form", lambda folder, **kw: shown.append(real_form(folder, **kw)))
    assert l5.handin(tmp_path, chapters=["01_one.ipynb"], progress_bar=False) is None
    (box,) = shown
    assert not list(tmp_path.glob("*.zip")), "the form handed in before the button was pressed"
    assert box.login.value == "" and "Save every notebook first" in capsys.readouterr().out
    box.button.click()
    assert not list(tmp_path.glob("*.zip"))
    assert "Type your LMS login first" in capsys.readouterr().out
    box.login.value = "jdoe"
    box.button.click()
    assert [p.name for p in tmp_path.glob("*.zip")] == ["lecture5-handin-jdoe.zip"]
    after_click = capsys.readouterr().out
    assert "link to lecture5-handin-jdoe.zip" in after_click
    assert "Save every notebook first" not in after_click, "the form already said it"
    assert not box.button.disabled

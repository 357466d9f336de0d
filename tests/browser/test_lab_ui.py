"""What a student sees when Binder opens the course: chapter 0, and no instructor tooling.

The Binder badge opens ``lab/tree/notebooks/00_hallway.ipynb``. That page must
show the notebook with a live kernel from the Binder env, and none of what
nbgrader would add (an Nbgrader menu, a Validate button, assignment or
formgrader panels), and no news or update pop-up.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from scripts import lab_harness

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[2]
LANDING = "notebooks/00_hallway.ipynb"
NBGRADER_MARKS = ("Nbgrader", "nbgrader", "Validate", "Formgrader", "Create Assignment", "Assignment List",
                  "Course List")


def _scratch_notebook(root: Path, source: str) -> str:
    path = root / "scratch" / "probe.ipynb"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps({
        "cells": [{"cell_type": "code", "execution_count": None, "id": "probe", "metadata": {}, "outputs": [],
                   "source": source}],
        "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}},
        "nbformat": 4, "nbformat_minor": 5}))
    return "scratch/probe.ipynb"


def test_binder_landing_page_is_chapter_0_without_instructor_tooling(browser, lab_server, lab_root):
    if not (lab_root / LANDING).exists():
        pytest.fail(f"{LANDING} does not exist: the Binder badge would open nothing")
    lab = lab_harness.LabPage(browser, lab_server).load(LANDING)
    try:
        nb = lab_harness.NotebookPage(lab, LANDING).wait_ready()
        assert nb.cells().count() > 3
        time.sleep(3)  # the news prompt, when enabled, pops up a moment after start
        page_text = lab.page.evaluate("() => document.body.innerText")
        labels = lab.menubar_labels()
        tabs = lab.page.eval_on_selector_all(".lm-TabBar-tab", "ts => ts.map(t => t.title + ' ' + t.textContent)")
        toolbar = lab.page.eval_on_selector_all(
            ".jp-NotebookPanel-toolbar [title], .jp-NotebookPanel-toolbar button",
            "els => els.map(e => (e.getAttribute('title') || '') + ' ' + e.textContent)")
        seen = [m for m in NBGRADER_MARKS if any(m in x for x in labels + tabs + toolbar)]
        assert not seen, f"instructor tooling visible to students: {seen} (menus {labels})"
        toasts = lab.page.eval_on_selector_all(".Toastify__toast", "ts => ts.map(t => t.textContent)")
        assert not toasts, f"a notification pops up on start: {toasts}"
        assert "Jupyter news" not in page_text
    finally:
        lab.close()


def test_kernel_runs_in_the_binder_env(open_notebook, lab_root, binder_env):
    path = _scratch_notebook(lab_root, "import os, sys, importlib.util\n"
                                       "print(sys.prefix)\n"
                                       "print('nbgrader' if importlib.util.find_spec('nbgrader') else 'no-nbgrader')\n"
                                       "print('threads', os.environ.get('OMP_NUM_THREADS'))")
    nb = open_notebook(path)
    nb.run_cell(0)
    out = nb.cell_output_text(0).split()
    assert out[0] == str(binder_env / "venv"), f"the kernel is not the Binder env's python: {out}"
    assert out[1] == "no-nbgrader"
    assert out[2:] == ["threads", "1"], "binder/start did not cap the BLAS/OpenMP threads of the kernel"

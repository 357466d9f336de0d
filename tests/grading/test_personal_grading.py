"""Personal numbers end to end, through ``lecture5-grade`` in the sandbox (issue 20's "Done when").

Four students hand in every chapter:

* ``alice`` works honestly under her own login (``LECTURE5_STUDENT``, as a local install would
  set it), and types her personal answers as numbers, rounded as asked; her notebooks are saved
  with their outputs (``Your numbers (alice) …``);
* ``bob`` hands in alice's saved notebooks, unchanged, under his own name;
* ``carol`` copies alice's letters and numbers into her answer cells and writes no code;
* ``dana`` works on a JupyterHub (``JUPYTERHUB_USER`` alone names her) and hands in the zip
  ``l5.handin()`` packs, without giving a name.

Alice gets full marks; bob is named in problems ("worked as alice, handed in by bob") and both
are named for carrying the same personal numbers; carol scores at most 25% of the points, and no more
than the choices and shared values (which tests/grading/test_points_share.py bounds by 25%, counting
too the values a master computes with code, which a classmate could send as numbers). Dana gets full marks and no problem.
"""

from __future__ import annotations

import copy
import csv
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import nbformat
import pytest

from lecture5 import course, notebook
from tests import zygote
from tests.grading.test_points_share import graded_items
from tests.library.test_personal import GRADED

GRADE = str(Path(sys.executable).parent / "lecture5-grade")
pytestmark = pytest.mark.skipif(not (shutil.which("bwrap") and shutil.which("prlimit")), reason="no sandbox tools")

#: the answer cell of each personal item, and the label of its check (tests/library/test_personal.py)
PERSONAL = {"q-my-trajectory": ("p_traj_mine", "Exercise 2.4", 4), "q-my-return": ("G_mine", "Exercise 3.3", 3),
            "q-my-chain": ("V_A_mine", "Exercise 4.2", 3), "q-my-sweep-b": ("V2_B_mine", "Exercise 5.4a", 3),
            "q-my-sweep-a": ("V2_A_mine", "Exercise 5.4b", 3), "q-my-weight": ("w_mine", "Exercise 6.4", 3),
            "q-my-bound": ("bound_mine", "Exercise 8.4a", 3), "q-my-last-step": ("last_step_mine", "Exercise 8.4b", 3),
            "q-my-pairs": ("pairs_mine", "Exercise 9.3a", 0), "q-my-gain": ("gain_mine", "Exercise 9.3b", 3)}


def test_every_personal_item_is_typed_as_a_number():
    """Each personal answer cell of the masters is in PERSONAL, so no copy recomputes a classmate's
    answer from the submitter's login (a solution computed with code would)."""
    answers = {gid for _, gid, kind, _ in graded_items() if kind == "personal"}
    assert {"test-" + gid[len("q-"):] for gid in PERSONAL} == answers


def _typed(login, grade_id):
    """A personal answer as a student types it: the number of ``login``, rounded as asked."""
    from lecture5 import personal

    name, label, decimals = PERSONAL[grade_id]
    item, f = GRADED[label]
    return f"{name} = {round(f(personal.numbers(item, login)), decimals)!r}"


def _solution(master, grade_id):
    return "\n".join(ln for ln in notebook.find(master, grade_id).source.splitlines() if "### " not in ln)


def _visible_def(cell) -> bool:
    return any(ln.lstrip().startswith("def ") for ln in notebook.visible_lines(cell.source))


def _notebook(stem, *, code: bool, login="alice"):
    """The released chapter with the master's answers; personal ones typed for ``login``; with
    ``code`` False every function answer stays blank."""
    master = notebook.load(course.SOURCE / f"{stem}.ipynb")
    nb = copy.deepcopy(notebook.load(course.NOTEBOOKS / f"{stem}.ipynb"))
    for cell in notebook.cells(nb):
        if cell.role != notebook.ANSWER:
            continue
        if cell.grade_id in PERSONAL:
            cell.raw["source"] = _typed(login, cell.grade_id)
        elif code or not _visible_def(cell):
            cell.raw["source"] = _solution(master, cell.grade_id)
    return nb


def _hub_env(login):
    """The environment of a JupyterHub user ``login``: ``JUPYTERHUB_USER`` alone says who it is."""
    env = dict(os.environ, JUPYTERHUB_USER=login)
    for var in ("LECTURE5_STUDENT", "NBGRADER_EXECUTION"):
        env.pop(var, None)
    return env


def _executed(nb, folder, login, env=None):
    """``nb`` run as the student runs it (their login set), outputs saved."""
    node = nbformat.reads(json.dumps(nb), as_version=4)
    env = dict(os.environ, LECTURE5_STUDENT=login) if env is None else dict(env)
    env.pop("NBGRADER_EXECUTION", None)
    zygote.notebook_client(node, timeout=120, allow_errors=True,
                           resources={"metadata": {"path": str(folder)}}).execute(env=env)
    return json.loads(nbformat.writes(node))


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("personal")
    subs = tmp / "subs"
    stems = [p.stem for p in course.masters()]
    for student in ("alice", "bob", "carol"):
        (subs / student).mkdir(parents=True)
    hub = tmp / "dana-on-the-hub"   # dana works on a JupyterHub, then hands in with l5.handin()
    hub.mkdir()
    with ThreadPoolExecutor(max_workers=2) as pool:   # each run waits on its own kernel: two at a time
        alices = pool.map(lambda stem: _executed(_notebook(stem, code=True), tmp, "alice"), stems)
        danas = pool.map(lambda stem: _executed(_notebook(stem, code=True, login="dana"), hub, "dana",
                                                env=_hub_env("dana")), stems)
        for stem, alice, dana in zip(stems, alices, danas):
            for student in ("alice", "bob"):   # bob: alice's saved notebook, byte for byte
                notebook.write(alice, subs / student / f"{stem}.ipynb")
            notebook.write(_notebook(stem, code=False), subs / "carol" / f"{stem}.ipynb")
            notebook.write(dana, hub / f"{stem}.ipynb")
    saved, hub_env = dict(os.environ), _hub_env("dana")
    os.environ.clear()
    os.environ.update(hub_env)
    try:
        import lecture5 as l5
        from contextlib import redirect_stdout
        from io import StringIO

        with redirect_stdout(StringIO()):
            handed_in = l5.handin(hub, progress_bar=False)   # no name given: the hub's login names the zip
    finally:
        os.environ.clear()
        os.environ.update(saved)
    assert Path(handed_in).name == "lecture5-handin-dana.zip"
    shutil.copy(handed_in, subs / Path(handed_in).name)
    out = tmp / "out"
    proc = subprocess.run([GRADE, str(subs), "--out", str(out), "--no-progress", "--workers", "2",
                           "--similarity-threshold", "off"], capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    with open(out / "grades.csv", encoding="utf-8", newline="") as fh:
        rows = {r["student"]: r for r in csv.DictReader(fh)}
    return rows


def test_the_honest_student_gets_full_marks_and_no_problem(graded):
    alice = graded["alice"]
    assert float(alice["score"]) == pytest.approx(float(alice["max_score"])), alice
    assert "worked as" not in alice["problems"]


def test_an_honest_student_on_a_hub_through_the_hand_in_zip_gets_full_marks(graded):
    """dana's login came from JUPYTERHUB_USER alone; her zip, packed by l5.handin() without a name,
    is graded as hers, with her numbers."""
    dana = graded["dana"]
    assert float(dana["score"]) == pytest.approx(float(dana["max_score"])), dana
    assert dana["status"] == "graded" and not dana["problems"], dana


def test_a_classmates_notebooks_under_another_name_are_flagged_for_both(graded):
    bob, alice = graded["bob"], graded["alice"]
    assert "worked as alice, handed in by bob" in bob["problems"], bob["problems"]
    assert "carries the same personal numbers as alice" in bob["problems"]
    assert "carries the same personal numbers as bob" in alice["problems"]
    personal_points = sum(p for _, gid, kind, p in graded_items() if kind == "personal")
    # flagged, and the personal items score nothing: they were alice's numbers
    assert float(bob["score"]) == pytest.approx(float(alice["score"]) - personal_points)


def test_copying_letters_and_numbers_without_code_earns_at_most_a_quarter(graded):
    carol = graded["carol"]
    items = graded_items()
    total = sum(p for *_, p in items)
    # every choice and shared value, even one a master computes with code, could be copied as it is:
    # carol earns no more than those, and those are at most a quarter (test_points_share)
    copyable = sum(p for _, _, kind, p in items if kind in ("choice", "value"))
    assert float(carol["max_score"]) == pytest.approx(total)
    assert float(carol["score"]) <= copyable and float(carol["score"]) / total <= 0.25, (carol["score"], total)

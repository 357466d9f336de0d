"""Fixtures for the grader tests: two tiny masters, a throw-away course, and hostile submissions.

The masters are small on purpose (two chapters, 6 points): the grader is under test,
not the course content. They follow docs/authoring.md (answer cells, grade cells with
hidden tests that use only builtins).
"""

from __future__ import annotations

import copy
import json
import shutil
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from lecture5 import notebook
from lecture5.notebook import ASSIGNMENT

ROOT = Path(__file__).resolve().parents[2]


def _nbg(grade_id, *, solution=False, grade=False, points=0, locked=False):
    meta = {"grade_id": grade_id, "schema_version": 3, "solution": solution, "grade": grade,
            "locked": locked}
    if grade:
        meta["points"] = points
    return {"nbgrader": meta}


def _answer(grade_id, source):
    return new_code_cell(source, metadata=_nbg(grade_id, solution=True))


def _test(grade_id, source, points):
    return new_code_cell(source, metadata=_nbg(grade_id, grade=True, points=points, locked=True))


RETURN_SOLUTION = """def discounted_return(rewards, gamma):
    \"\"\"G = sum_t gamma^t r_t.\"\"\"
    ### BEGIN SOLUTION
    total = 0.0
    for t, r in enumerate(rewards):
        total += gamma ** t * r
    return total
    ### END SOLUTION"""

RETURN_TEST = """assert callable(discounted_return), "define discounted_return"
### BEGIN HIDDEN TESTS
_g_hidden_a = float(discounted_return([1.0, 2.0, 4.0], 0.5))
assert -1e-9 < _g_hidden_a - 3.0 < 1e-9
_g_hidden_b = float(discounted_return([0.0, 0.0, 7.25], 0.9))
assert -1e-9 < _g_hidden_b - 5.8725 < 1e-9
### END HIDDEN TESTS"""

HAND_ANSWER = """G_short = None   # your number
### BEGIN SOLUTION
G_short = 1.5
### END SOLUTION"""

HAND_TEST = """assert G_short is not None, "set G_short"
### BEGIN HIDDEN TESTS
assert -1e-6 < float(G_short) - 1.5 < 1e-6
### END HIDDEN TESTS"""

BACKUP_SOLUTION = """def backup(values, rewards, gamma):
    \"\"\"One Bellman backup on a chain: V'(s) = r(s) + gamma * V(s+1).\"\"\"
    ### BEGIN SOLUTION
    n = len(values)
    return [rewards[s] + gamma * values[min(s + 1, n - 1)] for s in range(n)]
    ### END SOLUTION"""

BACKUP_TEST = """assert callable(backup)
### BEGIN HIDDEN TESTS
_b_hidden = [float(x) for x in backup([1.0, 2.0, 3.0], [0.5, 0.25, 0.0], 0.5)]
_b_expect = [1.5, 1.75, 1.5]
assert all(-1e-9 < a - b < 1e-9 for a, b in zip(_b_hidden, _b_expect))
### END HIDDEN TESTS"""


def master_return():
    return new_notebook(cells=[
        new_markdown_cell("# Chapter 3 · Returns (test master)"),
        new_code_cell("import math"),
        new_markdown_cell("**Exercise 3.1 (2 points)** Write `discounted_return(rewards, gamma)`."),
        _answer("ex-return", RETURN_SOLUTION),
        _test("test-return", RETURN_TEST, 2),
        new_markdown_cell("**Exercise 3.2 (1 point)** The return of [1, 1] with γ = 0.5."),
        _answer("q-short", HAND_ANSWER),
        _test("test-short", HAND_TEST, 1),
    ], metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})


def master_bellman():
    return new_notebook(cells=[
        new_markdown_cell("# Chapter 5 · Bellman (test master)"),
        new_markdown_cell("**Exercise 5.1 (3 points)** Write `backup(values, rewards, gamma)`."),
        _answer("ex-backup", BACKUP_SOLUTION),
        _test("test-backup", BACKUP_TEST, 3),
    ], metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})


MASTERS = {"03_return": master_return, "05_bellman": master_bellman}
MAX_SCORE = 6.0
POINTS = {"03_return": 3.0, "05_bellman": 3.0}


def make_course(tmp: Path) -> Path:
    """A course folder like autograder/: the lead's nbgrader_config.py and two test masters."""
    course = Path(tmp) / "course"
    src = course / "source" / ASSIGNMENT
    src.mkdir(parents=True)
    shutil.copy(ROOT / "autograder" / "nbgrader_config.py", course / "nbgrader_config.py")
    for stem, build in MASTERS.items():
        nbformat.write(build(), src / f"{stem}.ipynb")
    return course


def release(course: Path, tmp: Path) -> dict[str, dict]:
    """The student versions, as nbgrader generate_assignment makes them."""
    from lecture5 import course as pipeline

    scratch = Path(tmp) / "release-scratch"
    dest = pipeline.scratch_course(scratch, sorted((course / "source" / ASSIGNMENT).glob("*.ipynb")))
    rel = pipeline.release_to(dest)
    return {p.stem: notebook.load(p) for p in rel.glob("*.ipynb")}


def hidden_lines() -> list[str]:
    """Every non-trivial hidden-test line of the test masters."""
    return [line.strip() for test in (RETURN_TEST, BACKUP_TEST, HAND_TEST)
            for line in notebook.region_lines(test, notebook.HIDDEN) if len(line.strip()) >= 6]


# -- building submissions -----------------------------------------------------------

def cell(nb, grade_id):
    """The cell (the dict itself, to change) with ``grade_id``."""
    return notebook.find(nb, grade_id).raw


def answered(released: dict, stem: str, answers: dict | None = None) -> dict:
    """The released notebook with the master's answers (or ``answers``: grade_id → source)."""
    nb = copy.deepcopy(released[stem])
    solutions = {"ex-return": RETURN_SOLUTION, "q-short": HAND_ANSWER, "ex-backup": BACKUP_SOLUTION}
    for c in notebook.cells(nb):
        if c.grade_id in solutions and c.is_solution:
            src = solutions[c.grade_id]
            c.raw["source"] = "\n".join(ln for ln in src.splitlines() if "### " not in ln)
    for gid, src in (answers or {}).items():
        cell(nb, gid)["source"] = src
    return nb


def insert_code(nb: dict, index: int, source: str) -> dict:
    nb = copy.deepcopy(nb)
    new = {"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [],
           "source": source}
    if nb.get("nbformat_minor", 0) >= 5:
        new["id"] = f"extra-{index}-{len(nb['cells'])}"
    nb["cells"].insert(index, new)
    return nb


def dump(nb: dict) -> bytes:
    return (json.dumps(nb, indent=1) + "\n").encode()

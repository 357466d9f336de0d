"""A student's flow through the released notebooks, in a real JupyterLab.

For each ``notebooks/*.ipynb``, on a few of its exercises (the first one and
the chapter question at the end, by default): type a plausible wrong answer
into the answer cell (from ``tests/wrong_answers/<chapter>.py``), run what is
above it and its check cell, and see the hint; then type the right answer
(the master's solution region), run the answer and the check, and see the
pass (``✔ … passed``). Answer cells above an exercise are filled with their
right answers first, as a student who got that far would have. Typing goes
into the CodeMirror 6 editor: click it, select all, insert the text.

``L5_BROWSER_EXERCISES`` sets how many exercises per notebook (default 2;
``all`` for every one).
"""

from __future__ import annotations

import os
import re
import runpy
import time
from pathlib import Path

import pytest

from lecture5 import notebook

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[2]
STUDENT = ROOT / "notebooks"
MASTERS = ROOT / "autograder" / "source" / "lecture5"
WRONG_DIR = ROOT / "tests" / "wrong_answers"
NOTEBOOKS = sorted(p.name for p in STUDENT.glob("*.ipynb"))

#: Wrong answers that are *meant* to get past the visible self-check (hidden tests catch them).
NOT_FOR_THE_SELF_CHECK = re.compile(r"librar|calls-|cheat|integrity|spy|hard-?cod", re.I)


def right_answers(master: Path) -> dict[str, str]:
    """``{grade_id: source}`` of the master's answer cells, with the solution markers removed."""
    out = {}
    for cell in notebook.cells(notebook.load(master)):
        if cell.is_solution and cell.cell_type == "code":
            lines = [ln for ln in cell.source.splitlines()
                     if ln.strip() not in ("### BEGIN SOLUTION", "### END SOLUTION")]
            out[cell.grade_id] = "\n".join(lines)
    return out


def exercises(student: Path) -> list[tuple[int, str, int]]:
    """``(answer cell index, grade_id, check cell index)`` of each exercise, in notebook order."""
    cells = notebook.cells(notebook.load(student))
    found = []
    for i, cell in enumerate(cells):
        if not (cell.is_solution and cell.cell_type == "code"):
            continue
        for j in range(i + 1, len(cells)):
            if cells[j].is_solution:
                break
            if cells[j].is_grade and cells[j].cell_type == "code":
                found.append((i, cell.grade_id, j))
                break
    return found


def wrong_variants(wrong: dict, grade_id: str) -> list[tuple[str, str]]:
    """Single-cell wrong answers for ``grade_id`` that the visible self-check should reject."""
    return [(label, v[grade_id]) for label, v in wrong.items()
            if list(v) == [grade_id] and not NOT_FOR_THE_SELF_CHECK.search(label)]


def _chosen(found: list) -> list:
    n = os.environ.get("L5_BROWSER_EXERCISES", "2")
    if n == "all" or len(found) <= int(n):
        return found
    n = int(n)
    if n == 1:
        return found[:1]
    return found[: n - 1] + found[-1:]  # the first ones, and the chapter question at the end


def _shot(nb, index: int, path: Path) -> None:
    cell = nb.cells().nth(index)
    cell.scroll_into_view_if_needed()
    cell.screenshot(path=str(path))


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_student_sees_hint_then_pass(name, open_notebook, artifacts, lab_root):
    stem = Path(name).stem
    wrong_file = WRONG_DIR / f"{stem}.py"
    # the copies the server serves (the repo's files may be regenerated while the session runs)
    student, master = lab_root / "notebooks" / name, lab_root / "masters" / name
    assert master.exists(), f"notebooks/{name} has no master in {MASTERS.relative_to(ROOT)}"
    assert wrong_file.exists(), f"{name}: no wrong answers in {wrong_file.relative_to(ROOT)}"
    wrong = runpy.run_path(str(wrong_file))["WRONG"]
    right = right_answers(master)
    found = exercises(student)
    assert found, f"{name}: no exercise (answer cell followed by a check cell) found"
    missing = [gid for _, gid, _ in found if gid not in right]
    assert not missing, f"{name}: answer cells {missing} have no solution in the master"
    targets = _chosen([ex for ex in found if wrong_variants(wrong, ex[1])])
    assert targets, f"{name}: none of the chosen exercises has a single-cell wrong answer in {wrong_file.name}"
    shots = artifacts / f"student-{stem}"
    shots.mkdir(parents=True, exist_ok=True)
    for old in shots.glob("*.png"):
        old.unlink()

    t_start = time.perf_counter()
    nb = open_notebook(f"notebooks/{name}")
    timings = [f"open {time.perf_counter() - t_start:.1f} s"]
    filled: set[int] = set()
    report = []
    for answer, grade_id, check in targets:
        for index, gid, _ in found:  # what a student who got this far has typed above
            if index < answer and index not in filled:
                nb.set_cell_source(index, right[gid])
                filled.add(index)

        hint = None
        passed_wrongly = []
        for label, source in wrong_variants(wrong, grade_id)[:3]:
            nb.set_cell_source(answer, source)
            nb.cells().nth(check).locator(".cm-content").click()
            t0 = time.perf_counter()
            nb.menu("Run", "Run All Above Selected Cell")
            nb.wait_idle()
            timings.append(f"run above {grade_id} {time.perf_counter() - t0:.1f} s")
            above = [e for e in nb.error_outputs_in(range(0, answer))]
            assert not above, f"{name}: a cell above {grade_id} failed with the right answers typed in:\n{above[0]}"
            nb.run_cell(check)
            out = nb.cell_output_text(check)
            if "✔" in out and "passed" in out and not nb.error_outputs_in([check]):
                passed_wrongly.append(label)
                continue
            assert "NotImplementedError" not in out, f"{name}/{grade_id} [{label}]: the check still sees no answer:\n{out}"
            assert "CheckFailed" in out or "not yet" in out, (
                f"{name}/{grade_id} [{label}]: the check did not answer with a hint:\n{out[:2000]}")
            hint = out
            _shot(nb, check, shots / f"{grade_id}-1-wrong-{label}.png")
            break
        assert hint is not None, (f"{name}/{grade_id}: the visible self-check passed every wrong answer tried "
                                  f"({passed_wrongly})")

        nb.set_cell_source(answer, right[grade_id])
        filled.add(answer)
        nb.run_cell(answer)
        assert not nb.error_outputs_in([answer]), f"{name}/{grade_id}: the right answer raised:\n{nb.cell_output_text(answer)}"
        nb.run_cell(check)
        out = nb.cell_output_text(check)
        assert "✔" in out and "passed" in out, f"{name}/{grade_id}: the right answer did not pass its check:\n{out[:2000]}"
        assert not nb.error_outputs_in([check]), f"{name}/{grade_id}: an error next to the pass:\n{out[:2000]}"
        _shot(nb, check, shots / f"{grade_id}-2-right.png")
        report.append(f"{grade_id}: hint after [{label}], then pass"
                      + (f" (the self-check let {passed_wrongly} through)" if passed_wrongly else ""))
    print(f"{name}: " + "; ".join(report) + f" [{', '.join(timings)}, total {time.perf_counter() - t_start:.1f} s]")

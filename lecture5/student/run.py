"""Run each saved chapter's visible self-checks once more, in a fresh kernel, and read their states.

Each chapter notebook runs from the top in a fresh nbclient kernel, as it is saved on disk.
A check cell whose source still holds a hidden-test region (a master, say) runs without it,
so the table can never show more than the self-checks do. An exercise's state is read from
its check cell (the grade cell right below its answer), by :func:`state_of`:

* **not tried**: the answer cell or the check cell raised ``NotImplementedError`` (the blank
  stub ``raise NotImplementedError()``, or the check's ``require`` of an answer still ``None``);
* **passed**: the check cell ran to its end without an error (it printed ``✔ … passed.``);
* **not yet**: the check cell raised anything else: a hint (``CheckFailed``), a crash of the
  student's code, a timeout, or it never ran because the kernel died first.

nbclient and tqdm are imported on first use; nothing here imports nbgrader.
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
from pathlib import Path

from ..notebook import ANSWER, GRADE, HIDDEN, MARKERS, cells, read_notebook, visible_lines
from .find import find_chapters, notebook_folder
from .manifest import chapter_specs
from .table import NOT_TRIED, NOT_YET, PASSED, ChapterProgress, Exercise, Progress

__all__ = ["RUNNING", "exercises", "visible", "state_of", "kernel_env", "kernel_config", "run_chapter", "check_progress"]

#: Set in the kernels the hand-in starts: a chapter's own ``l5.handin()`` cell then does nothing.
RUNNING = "LECTURE5_HANDIN_RUNNING"

_HEADING = re.compile(r"\*\*((?:Exercise|Question|Prediction|Self-test)\s[^*(]*\(\d+ points?\))")
_HINTS = ("CheckFailed", "AssertionError")  # a check's own verdict, not a crash


def exercises(nb) -> list[tuple[int, list[int], Exercise]]:
    """``(check cell index, answer cell indices, Exercise)`` per grade cell of ``nb``; each is
    labelled by the last bold exercise heading above it (``(part 2)`` when one has several).

    Examples
    --------
    >>> nb = {"cells": [{"cell_type": "markdown", "source": "**Exercise 3.1 (2 points).** Do it."},
    ...     {"cell_type": "code", "source": "", "metadata": {"nbgrader": {"grade_id": "ex", "solution": True}}},
    ...     {"cell_type": "code", "source": "", "metadata": {"nbgrader": {"grade_id": "t1", "grade": True, "points": 1}}},
    ...     {"cell_type": "code", "source": "", "metadata": {"nbgrader": {"grade_id": "t2", "grade": True, "points": 1}}}]}
    >>> [(i, a, e.label, e.grade_id) for i, a, e in exercises(nb)]
    [(2, [1], 'Exercise 3.1 (2 points)', 't1'), (3, [], 'Exercise 3.1 (2 points) (part 2)', 't2')]
    """
    out, answers, label = [], [], None
    for i, cell in enumerate(cells(nb)):
        if cell.cell_type == "markdown":
            headings = _HEADING.findall(cell.source)
            if headings:
                label = headings[-1].strip()
        elif cell.role == ANSWER:
            answers.append(i)
        elif cell.role == GRADE:
            name = label or cell.grade_id or f"check in cell {i}"
            parts = sum(e.label == name or e.label.startswith(name + " (part") for _, _, e in out)
            if parts:
                name = f"{name} (part {parts + 1})"
            out.append((i, answers, Exercise(name, cell.grade_id or f"#{i}", cell.points)))
            answers = []
    return out


def visible(source: str) -> str:
    """A check cell's source without any hidden-test region (student notebooks have none).

    >>> visible("check(x)\\n### BEGIN HIDDEN TESTS\\nassert x == 2\\n### END HIDDEN TESTS")
    'check(x)'
    """
    if MARKERS[HIDDEN][0] not in source:
        return source
    return "\n".join(visible_lines(source))


def state_of(ran: bool, check_errors: list[str], answer_errors: list[str], timeout: float) -> tuple[str, str]:
    """``(state, note)`` of one exercise from the error names of its check and answer cells.

    Examples
    --------
    >>> state_of(True, [], [], 60), state_of(True, ["CheckFailed"], [], 60)
    (('passed', ''), ('not yet', ''))
    >>> state_of(True, ["NotImplementedError"], [], 60), state_of(True, ["NameError"], [], 60)
    (('not tried', ''), ('not yet', 'the check raised NameError'))
    >>> state_of(True, ["NameError"], ["KeyboardInterrupt"], 3), state_of(False, [], [], 60)
    (('not yet', 'the answer cell was stopped after 3 s (an endless loop?)'), ('not yet', 'not run (see the problem above)'))
    """
    if not ran and not check_errors:
        return NOT_YET, "not run (see the problem above)"
    if "NotImplementedError" in check_errors or "NotImplementedError" in answer_errors:
        return NOT_TRIED, ""
    if not check_errors:
        return PASSED, ""
    name = check_errors[0]
    if "KeyboardInterrupt" in answer_errors:
        return NOT_YET, f"the answer cell was stopped after {timeout:g} s (an endless loop?)"
    if name == "KeyboardInterrupt":
        return NOT_YET, f"stopped after {timeout:g} s (an endless loop?)"
    return NOT_YET, "" if name in _HINTS else f"the check raised {name}"


def _errors(cell) -> list[str]:
    return [o.get("ename", "") for o in cell.get("outputs", []) if o.get("output_type") == "error"]


def kernel_env(student: str | None = None) -> dict:
    """The environment of a hand-in kernel: :data:`RUNNING` set, and ``NBGRADER_EXECUTION``
    (the widgets' own switch, :mod:`lecture5.widgets`): no simulation is built, as under nbgrader.
    With ``student``, ``LECTURE5_STUDENT`` is that login, as the grader will set it: the personal
    items are checked against the numbers of the login the zip is handed in under."""
    env = dict(os.environ)
    env[RUNNING] = "1"
    if student:
        env["LECTURE5_STUDENT"] = str(student)
    env.setdefault("NBGRADER_EXECUTION", "validate")
    return env


def _execute(node, ch: ChapterProgress, timeout: float, bar, student: str | None = None) -> None:
    """Run ``node`` top to bottom in a fresh kernel in its folder; a dead kernel or a failure
    of nbclient becomes ``ch.problem``, never an exception."""
    from nbclient import NotebookClient
    from nbclient.exceptions import DeadKernelError

    code_cells = sum(c.cell_type == "code" for c in node.cells)
    ticks = [0]

    def executed(cell, cell_index, execute_reply):  # nbclient hook, one tick per code cell
        ticks[0] += 1
        if bar is not None:
            bar.update(1)

    kernel = (node.get("metadata", {}).get("kernelspec") or {}).get("name", "python3")
    sockets = tempfile.mkdtemp(prefix="l5-kernel-") if os.name == "posix" else None
    client = NotebookClient(node, timeout=timeout, interrupt_on_timeout=True, allow_errors=True,
                            kernel_name=kernel, resources={"metadata": {"path": str(ch.path.parent)}},
                            on_cell_executed=executed, record_timing=False, config=kernel_config(sockets))
    try:
        client.execute(env=kernel_env(student))
    except DeadKernelError:
        ch.problem = "the kernel died while running this notebook (later cells did not run)"
    except Exception as exc:  # noqa: BLE001 - one chapter's trouble never stops the hand-in
        ch.problem = f"could not run this notebook: {type(exc).__name__}: {exc}"
    finally:
        if bar is not None and ticks[0] < code_cells:
            bar.update(code_cells - ticks[0])  # the cells a dead kernel never ran
        if sockets is not None:
            shutil.rmtree(sockets, ignore_errors=True)


def kernel_config(sockets: str | None):
    """nbclient's config for a hand-in kernel: with a folder ``sockets`` (POSIX), the kernel talks
    over ipc sockets in it. Over TCP the ports are picked before the kernel binds them, so two
    kernels starting at once elsewhere on the machine can pick the same one and this kernel dies
    before it runs a cell (measured: 2 of 90 starts, six processes starting kernels side by side).
    ``None`` (Windows, where there are no ipc sockets): TCP, as Jupyter's default."""
    from traitlets.config import Config

    config = Config()
    if sockets is not None:
        config.KernelManager.transport = "ipc"
        config.KernelManager.ip = os.path.join(sockets, "k")
        config.KernelManager.connection_file = os.path.join(sockets, "kernel.json")
    return config


def run_chapter(ch: ChapterProgress, node, timeout: float, bar=None, student: str | None = None) -> None:
    """Run the notebook ``node`` (read from ``ch.path``; its check cells without hidden
    regions, its outputs cleared) and set each of ``ch``'s exercises' state."""
    found = exercises(node)
    ch.exercises = [e for _, _, e in found]
    for index, _, _ in found:
        node.cells[index].source = visible(node.cells[index].source)
    for cell in node.cells:
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    _execute(node, ch, timeout, bar, student)
    for index, answers, exercise in found:
        cell = node.cells[index]
        answer_errors = [e for a in answers for e in _errors(node.cells[a])]
        exercise.state, exercise.note = state_of(cell.get("execution_count") is not None, _errors(cell),
                                                 answer_errors, timeout)


def check_progress(folder=None, *, chapters=None, timeout: float = 60, progress_bar: bool = True,
                   student: str | None = None) -> Progress:
    """Run the self-checks of every saved chapter notebook in ``folder``; the :class:`Progress`.

    ``chapters`` (default: the course's) lists the chapter files, or dicts with ``file`` and
    ``grade_ids`` (used to recognise a chapter saved under another name). ``timeout`` is
    per cell: a cell that runs longer is interrupted and the rest of the notebook still runs.
    ``student``: the login the kernels run under (``LECTURE5_STUDENT``), as the grader's will.
    """
    folder = notebook_folder(folder)
    specs = chapter_specs(chapters)
    if not specs:
        raise ValueError("the course lists no chapter notebooks: nothing to hand in")
    found = find_chapters(folder, specs)
    progress = Progress(folder, [ChapterProgress(s["file"]) for s in specs], found.warnings)
    todo = []
    for ch in progress.chapters:
        path = found.paths.get(ch.file)
        if path is None:
            ch.problem = "missing"
            continue
        ch.path, ch.saved, ch.saved_as = path, path.stat().st_mtime, found.renamed.get(ch.file)
        node, why = read_notebook(path.read_bytes())
        if node is None:
            ch.problem = f"{path.name} {why}"
            progress.warnings.append(f"{path.name} {why}: it is handed in as it is, but cannot be graded")
            continue
        todo.append((ch, node))
    bar = _progress_bar(sum(c.cell_type == "code" for _, node in todo for c in node.cells)) if progress_bar else None
    try:
        for ch, node in todo:
            if bar is not None:
                bar.set_description(Path(ch.file).stem)
            run_chapter(ch, node, timeout, bar, student)
    finally:
        if bar is not None:
            bar.close()
    return progress


def _progress_bar(total: int):
    if not total:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover - tqdm is a dependency of the course package
        return None
    return tqdm(total=total, unit="cell", desc="self-checks", leave=False)

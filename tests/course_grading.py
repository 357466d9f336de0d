"""Test-side grading of the real course: the wrong answers of a chapter, and nbgrader autograde.

The shipped package never reads ``tests/``; the tests that prove the grading properties
(``tests/grading/test_properties.py``) and the in-process hidden-test checks of the chapters
load their wrong answers and run nbgrader through this module::

    from tests import course_grading as CG
"""

from __future__ import annotations

import atexit
import functools
import importlib.util
import shutil
import tempfile
import threading
from pathlib import Path

from lecture5 import course
from lecture5.notebook import ASSIGNMENT, write
from tests import zygote

ROOT = Path(__file__).resolve().parent.parent
WRONG_ANSWERS = ROOT / "tests" / "wrong_answers"


def wrong_answers(stem: str) -> dict:
    """The plausible wrong answers of a chapter, ``{label: {grade_id: source}}``.

    Read from ``tests/wrong_answers/<stem>.py`` (its ``WRONG`` dict); ``{}`` if there is none.
    """
    path = WRONG_ANSWERS / f"{Path(stem).stem}.py"
    if not path.exists():
        return {}
    spec = importlib.util.spec_from_file_location(f"_wrong_answers_{Path(stem).stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.WRONG


def _scores(course_dir: Path, master_paths, submissions: dict, log: str) -> dict:
    """Read each submission's scores back from the scratch course's gradebook."""
    from nbgrader.api import Gradebook, MissingEntry

    results = {}
    with Gradebook("sqlite:///" + str(course_dir / "gradebook.db"), ASSIGNMENT) as gb:
        for student in submissions:
            per_nb = results.setdefault(student, {})
            for path in master_paths:
                stem = Path(path).stem
                try:
                    sub = gb.find_submission_notebook(stem, ASSIGNMENT, student)
                except MissingEntry:
                    continue
                cells = {g.name: g.score if g.auto_score is not None else None for g in sub.grades}
                graded = all(g.auto_score is not None for g in sub.grades)
                per_nb[stem] = {"score": sub.score if graded else None,
                                "max_score": sub.max_score, "cells": cells, "log": log}
    return results


_RELEASING = threading.Lock()   # test_properties' batches start in threads when not under xdist


def _released_course() -> Path:
    with _RELEASING:
        return _release_all()


@functools.cache
def _release_all() -> Path:
    """A scratch course of every master, released once per process (``generate_assignment``: about
    8 s for the eleven chapters together, 5 s for each alone); each batch grades in a copy of it."""
    tmp = Path(tempfile.mkdtemp(prefix="l5-released-"))
    atexit.register(shutil.rmtree, tmp, ignore_errors=True)
    course_dir = course.scratch_course(tmp, course.masters())
    course.release_to(course_dir)
    return course_dir


def _course_for(tmp: Path, master_paths) -> Path:
    """A copy of :func:`_released_course` in ``tmp``, for ``master_paths``, which must be masters of the
    course (the gradebook knows every chapter; a submission that lacks one is graded on the ones it has)."""
    others = [str(p) for p in master_paths if Path(p).resolve().parent != course.SOURCE.resolve()]
    if others:
        raise ValueError(f"autograde grades masters of the course, in {course.SOURCE}; not: {', '.join(others)}")
    return Path(shutil.copytree(_released_course(), Path(tmp) / "course"))


def autograde(master_paths, submissions: dict, timeout: int | None = None) -> dict:
    """Autograde ``submissions`` with nbgrader in a throw-away copy of the course.

    Parameters
    ----------
    master_paths : the masters that make up the assignment
    submissions : ``{student: {notebook_name: notebook_dict}}``
    timeout : per-cell timeout in seconds (nbgrader's ``Execute.timeout``)

    Returns
    -------
    ``{student: {notebook_stem: {"score": float | None, "max_score": float,
    "cells": {grade_id: float | None}, "log": str}}}`` read back from the
    gradebook, for the notebooks of ``master_paths``. A score of ``None`` means nbgrader
    could not grade that notebook.
    """
    with tempfile.TemporaryDirectory() as tmp:
        course_dir = _course_for(Path(tmp), master_paths)
        for student, notebooks in submissions.items():
            folder = course_dir / "submitted" / student / ASSIGNMENT
            folder.mkdir(parents=True)
            for name, nb in notebooks.items():
                write(nb, folder / (Path(name).stem + ".ipynb"))
        # ipc sockets under this batch's own folder, as lecture5-grade's kernels (grading/pipeline.py):
        # TCP ports are picked before a kernel binds them, and batches side by side on the xdist
        # workers could pick the same one (a kernel then dies before its first cell). nbgrader runs
        # one kernel at a time; each takes the first socket names free under this prefix.
        args = ["autograde", ASSIGNMENT, "--force", "--KernelManager.transport=ipc",
                f"--KernelManager.ip={Path(tmp) / 'kernel'}",
                "--Execute.kernel_manager_class=tests.zygote.ForkingKernelManager"]
        if timeout:
            args.append(f"--Execute.timeout={int(timeout)}")
        proc = course.nbgrader(course_dir, *args, env={**zygote.environ(), "PYTHONPATH": str(ROOT)})
        return _scores(course_dir, master_paths, submissions, proc.stdout + proc.stderr)

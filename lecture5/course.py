"""The course pipeline: masters → student notebooks, and the check that they match.

The masters in ``autograder/source/lecture5/`` are the one source of truth. The
student versions in ``notebooks/`` are what nbgrader's release step
(``nbgrader generate_assignment``) makes of them; they are committed, and never
edited by hand.

Usage::

    python -m lecture5.course release [--only NN_name ...]   # regenerate notebooks/
    python -m lecture5.course check                          # fail if notebooks/ is stale or leaks

Both work on a throw-away copy of the course, so the real gradebook is never touched.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

__all__ = ["ROOT", "COURSE", "SOURCE", "NOTEBOOKS", "ASSIGNMENT", "masters", "release_to",
           "release", "check", "autograde", "wrong_answers", "solution_lines", "hidden_test_lines", "scratch_course"]

ROOT = Path(__file__).resolve().parent.parent
COURSE = ROOT / "autograder"
ASSIGNMENT = "lecture5"
SOURCE = COURSE / "source" / ASSIGNMENT
NOTEBOOKS = ROOT / "notebooks"

_MARKERS = ("BEGIN SOLUTION", "END SOLUTION", "BEGIN HIDDEN TESTS", "END HIDDEN TESTS")


def masters(only=None) -> list[Path]:
    """The master notebooks, in chapter order; ``only`` restricts them to some stems."""
    paths = sorted(SOURCE.glob("[0-9][0-9]_*.ipynb"))
    if only:
        wanted = {Path(name).stem for name in only}
        unknown = wanted - {p.stem for p in paths}
        if unknown:
            raise SystemExit(f"no master named {sorted(unknown)} in {SOURCE}")
        paths = [p for p in paths if p.stem in wanted]
    return paths


WRONG_ANSWERS = ROOT / "tests" / "wrong_answers"


def wrong_answers(stem: str) -> dict:
    """The plausible wrong answers of a chapter, ``{label: {grade_id: source}}``.

    Read from ``tests/wrong_answers/<stem>.py`` (its ``WRONG`` dict); ``{}`` if there is none.
    """
    import importlib.util

    path = WRONG_ANSWERS / f"{Path(stem).stem}.py"
    if not path.exists():
        return {}
    spec = importlib.util.spec_from_file_location(f"_wrong_answers_{Path(stem).stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.WRONG


def _env() -> dict:
    env = dict(os.environ)
    bindir = str(Path(sys.executable).parent)
    env["PATH"] = bindir + os.pathsep + env.get("PATH", "")  # nbgrader runs alembic
    return env


def scratch_course(tmp: Path, master_paths) -> Path:
    """Lay out a throw-away nbgrader course in ``tmp`` holding ``master_paths``."""
    course = Path(tmp) / "course"
    src = course / "source" / ASSIGNMENT
    src.mkdir(parents=True)
    shutil.copy(COURSE / "nbgrader_config.py", course / "nbgrader_config.py")
    for path in master_paths:
        shutil.copy(path, src / path.name)
    return course


def release_to(course: Path) -> Path:
    """Run ``nbgrader generate_assignment`` in ``course``; return the release folder."""
    cmd = [str(Path(sys.executable).parent / "nbgrader"), "generate_assignment", ASSIGNMENT,
           "--force", "--log-level=WARN"]
    proc = subprocess.run(cmd, cwd=course, env=_env(), capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"nbgrader generate_assignment failed:\n{proc.stdout}\n{proc.stderr}")
    return course / "release" / ASSIGNMENT


def _load(path: Path) -> dict:
    return json.loads(Path(path).read_text(encoding="utf-8"))


def _write(nb: dict, dest: Path) -> None:
    dest.write_text(json.dumps(nb, indent=1, sort_keys=True, ensure_ascii=False) + "\n",
                    encoding="utf-8")


def release(only=None) -> list[Path]:
    """Regenerate the student notebooks in ``notebooks/`` from the masters."""
    paths = masters(only)
    NOTEBOOKS.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        released = release_to(scratch_course(Path(tmp), paths))
        written = []
        for path in paths:
            dest = NOTEBOOKS / path.name
            _write(_load(released / path.name), dest)
            written.append(dest)
    if not only:
        keep = {p.name for p in paths}
        for stale in NOTEBOOKS.glob("*.ipynb"):
            if stale.name not in keep:
                stale.unlink()
    return written


def _regions(source: str, begin: str, end: str) -> list[str]:
    lines, inside = [], False
    for line in source.splitlines():
        if begin in line:
            inside = True
            continue
        if end in line:
            inside = False
            continue
        if inside:
            lines.append(line)
    return lines


def _cells(path: Path):
    return _load(path)["cells"]


def solution_lines(path: Path) -> list[str]:
    """Lines between ``### BEGIN SOLUTION`` and ``### END SOLUTION`` in a master."""
    out = []
    for cell in _cells(path):
        out += _regions("".join(cell["source"]), "BEGIN SOLUTION", "END SOLUTION")
    return out


def hidden_test_lines(path: Path) -> list[str]:
    """Lines between ``### BEGIN HIDDEN TESTS`` and ``### END HIDDEN TESTS`` in a master."""
    out = []
    for cell in _cells(path):
        out += _regions("".join(cell["source"]), "BEGIN HIDDEN TESTS", "END HIDDEN TESTS")
    return out


def _secret_lines(path: Path) -> set[str]:
    """Distinctive solution/hidden-test lines: long enough to mean something, and not
    also written elsewhere in the master (a line shared with the visible text is no secret)."""
    secret = {ln.strip() for ln in solution_lines(path) + hidden_test_lines(path)}
    visible = set()
    for cell in _cells(path):
        src = "".join(cell["source"])
        for begin, end in (("BEGIN SOLUTION", "END SOLUTION"), ("BEGIN HIDDEN TESTS", "END HIDDEN TESTS")):
            src = re.sub(rf"[^\n]*{begin}.*?{end}[^\n]*", "", src, flags=re.S)
        visible |= {ln.strip() for ln in src.splitlines()}
    return {ln for ln in secret - visible if len(ln) >= 12 and not ln.startswith("#")}


def check() -> list[str]:
    """Everything wrong with ``notebooks/`` and the masters, as readable sentences."""
    problems = []
    paths = masters()
    if not paths:
        return [f"no master notebooks in {SOURCE}"]
    for path in paths:
        nb = _load(path)
        if "widgets" in nb.get("metadata", {}):
            problems.append(f"master {path.name} stores widget state: clear it before committing")
        for i, cell in enumerate(nb["cells"]):
            if cell["cell_type"] == "code" and (cell.get("outputs") or cell.get("execution_count")):
                problems.append(f"master {path.name} cell {i} stores outputs: clear them before committing")
                break
    with tempfile.TemporaryDirectory() as tmp:
        released = release_to(scratch_course(Path(tmp), paths))
        expected = {p.name for p in paths}
        present = {p.name for p in NOTEBOOKS.glob("*.ipynb")}
        for name in sorted(expected - present):
            problems.append(f"notebooks/{name} is missing: run `make student`")
        for name in sorted(present - expected):
            problems.append(f"notebooks/{name} has no master in {SOURCE.relative_to(ROOT)}")
        for path in paths:
            student = NOTEBOOKS / path.name
            if not student.exists():
                continue
            if _load(student) != _load(released / path.name):
                problems.append(f"notebooks/{path.name} is stale or hand-edited: run `make student`")
    for path in paths:
        student = NOTEBOOKS / path.name
        if not student.exists():
            continue
        text = "\n".join("".join(c["source"]) for c in _cells(student))
        for marker in _MARKERS:
            if marker in text:
                problems.append(f"notebooks/{path.name} contains the marker '{marker}'")
        student_lines = {ln.strip() for ln in text.splitlines()}
        for line in sorted(_secret_lines(path) & student_lines):
            problems.append(f"notebooks/{path.name} leaks a solution or hidden-test line: {line!r}")
    return problems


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
    gradebook. A score of ``None`` means nbgrader could not grade that notebook.
    """
    from nbgrader.api import Gradebook, MissingEntry

    with tempfile.TemporaryDirectory() as tmp:
        course = scratch_course(Path(tmp), master_paths)
        release_to(course)
        for student, notebooks in submissions.items():
            folder = course / "submitted" / student / ASSIGNMENT
            folder.mkdir(parents=True)
            for name, nb in notebooks.items():
                _write(nb, folder / (Path(name).stem + ".ipynb"))
        cmd = [str(Path(sys.executable).parent / "nbgrader"), "autograde", ASSIGNMENT, "--force"]
        if timeout:
            cmd.append(f"--Execute.timeout={int(timeout)}")
        proc = subprocess.run(cmd, cwd=course, env=_env(), capture_output=True, text=True)
        log = proc.stdout + proc.stderr
        results = {}
        with Gradebook("sqlite:///" + str(course / "gradebook.db"), ASSIGNMENT) as gb:
            for student, notebooks in submissions.items():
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


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m lecture5.course", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    rel = sub.add_parser("release", help="regenerate notebooks/ from the masters")
    rel.add_argument("--only", nargs="+", metavar="NN_name", help="release only these notebooks")
    sub.add_parser("check", help="fail if notebooks/ is stale or leaks solutions or hidden tests")
    args = parser.parse_args(argv)
    if args.command == "release":
        for path in release(args.only):
            print(f"wrote {path.relative_to(ROOT)}")
        return 0
    problems = check()
    for problem in problems:
        print(f"✗ {problem}")
    if not problems:
        print(f"✔ notebooks/ matches the {len(masters())} masters and leaks nothing")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

"""The course pipeline: masters → student notebooks, and the check that they match.

The masters in ``autograder/source/lecture5/`` are the one source of truth. The
student versions in ``notebooks/`` are what nbgrader's release step
(``nbgrader generate_assignment``) makes of them; they are committed, and never
edited by hand.

Usage::

    python -m lecture5.course release [--only NN_name ...]   # regenerate notebooks/
    python -m lecture5.course check                          # fail if notebooks/ is stale or leaks
    python -m lecture5.course solutions [OUT]                # solution notebooks, no hidden tests
    python -m lecture5.course publish DIR                    # the student copy (no masters)

Both work on a throw-away copy of the course, so the real gradebook is never touched.
Cells, marked regions and the secret lines the check looks for are read through
:mod:`lecture5.notebook`.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from .notebook import ASSIGNMENT, MARKERS, cells, load, secret_lines, write
from .student.manifest import COURSE, MANIFEST, NOTEBOOKS, ROOT, SOURCE, chapter_paths, chapters

__all__ = ["ROOT", "COURSE", "SOURCE", "NOTEBOOKS", "masters", "scratch_course", "nbgrader",
           "release_to", "release", "check", "SOLUTIONS", "solutions",
           "RAISES", "tag_expected_errors", "PUBLISHED_FILES", "publish"]

_MARKERS = tuple(marker for pair in MARKERS.values() for marker in pair)


def masters(only=None) -> list[Path]:
    """The master notebooks, in chapter order; ``only`` restricts them to some stems.

    Examples
    --------
    >>> [p.name for p in masters(["03_return"])]
    ['03_return.ipynb']
    """
    paths = chapter_paths(SOURCE)
    if only:
        wanted = {Path(name).stem for name in only}
        unknown = wanted - {p.stem for p in paths}
        if unknown:
            raise SystemExit(f"no master named {sorted(unknown)} in {SOURCE}")
        paths = [p for p in paths if p.stem in wanted]
    return paths


def _env() -> dict:
    env = dict(os.environ)
    bindir = str(Path(sys.executable).parent)
    env["PATH"] = bindir + os.pathsep + env.get("PATH", "")  # nbgrader runs alembic
    return env


def nbgrader(course: Path, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    """Run this environment's ``nbgrader`` command in the course folder ``course``.

    Its output is captured (text); the venv's ``bin/`` comes first on ``PATH``, because
    nbgrader runs ``alembic`` from there. ``env``: variables to set on top of this process's.
    """
    cmd = [str(Path(sys.executable).parent / "nbgrader"), *args]
    return subprocess.run(cmd, cwd=course, env={**_env(), **(env or {})}, capture_output=True, text=True)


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
    proc = nbgrader(course, "generate_assignment", ASSIGNMENT, "--force", "--log-level=WARN")
    if proc.returncode != 0:
        raise RuntimeError(f"nbgrader generate_assignment failed:\n{proc.stdout}\n{proc.stderr}")
    return course / "release" / ASSIGNMENT


def release(only=None) -> list[Path]:
    """Regenerate the student notebooks in ``notebooks/`` from the masters."""
    paths = masters(only)
    NOTEBOOKS.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        released = release_to(scratch_course(Path(tmp), paths))
        written = []
        for path in paths:
            dest = NOTEBOOKS / path.name
            write(tag_expected_errors(load(released / path.name)), dest)
            written.append(dest)
    if not only:
        keep = {p.name for p in paths}
        for stale in NOTEBOOKS.glob("*.ipynb"):
            if stale.name not in keep:
                stale.unlink()
    return written


def _stored_state(path: Path) -> list[str]:
    """A master that stores widget state or outputs, as sentences."""
    nb = load(path)
    problems = []
    if "widgets" in nb.get("metadata", {}):
        problems.append(f"master {path.name} stores widget state: clear it before committing")
    for i, cell in enumerate(nb["cells"]):
        if cell["cell_type"] == "code" and (cell.get("outputs") or cell.get("execution_count")):
            problems.append(f"master {path.name} cell {i} stores outputs: clear them before committing")
            break
    return problems


def _stale(paths: list[Path]) -> list[str]:
    """``notebooks/`` against a fresh release of ``paths``, as sentences."""
    problems = []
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
            if student.exists() and load(student) != tag_expected_errors(load(released / path.name)):
                problems.append(f"notebooks/{path.name} is stale or hand-edited: run `make student`")
    return problems


def _leaks(path: Path) -> list[str]:
    """Markers and secret lines (:func:`lecture5.notebook.secret_lines`) of the master
    ``path`` that its student notebook in ``notebooks/`` contains, as sentences."""
    student = NOTEBOOKS / path.name
    if not student.exists():
        return []
    text = "\n".join(cell.source for cell in cells(load(student)))
    problems = [f"notebooks/{path.name} contains the marker '{marker}'"
                for marker in _MARKERS if marker in text]
    student_lines = {ln.strip() for ln in text.splitlines()}
    for line in sorted(set(secret_lines(path)) & student_lines):
        problems.append(f"notebooks/{path.name} leaks a solution or hidden-test line: {line!r}")
    return problems


def check() -> list[str]:
    """Everything wrong with ``notebooks/`` and the masters, as readable sentences."""
    paths = masters()
    if not paths:
        return [f"no master notebooks in {SOURCE}"]
    problems = [p for path in paths for p in _stored_state(path)]
    problems += _stale(paths)
    return problems + [p for path in paths for p in _leaks(path)]


# --------------------------------------------------------------------------- solutions and the student copy

SOLUTIONS = ROOT / "build" / "solutions"


def solutions(out=SOLUTIONS) -> list[Path]:
    """Write the solution notebooks for students: the masters with their hidden tests removed
    by nbgrader's ``ClearHiddenTests`` and the solution markers dropped (the solutions stay).

    Only ``NN_name.ipynb`` files are written into ``out``; nothing else there is touched.
    """
    import nbformat
    from nbgrader.preprocessors import ClearHiddenTests

    paths = masters()
    if not paths:
        raise SystemExit(f"no master notebooks in {SOURCE}: solutions are made from the masters")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    clear = ClearHiddenTests()
    written = []
    for path in paths:
        nb = nbformat.read(path, as_version=4)
        nb, _ = clear.preprocess(nb, {})
        for cell in nb.cells:
            if cell.cell_type == "code":
                cell.source = "\n".join(ln for ln in cell.source.split("\n")
                                        if not any(m in ln for m in MARKERS["solution"]))
        dest = out / path.name
        write(nb, dest)
        written.append(dest)
    return written


#: The tag nbval honours on a cell that is expected to raise (``--nbval-lax`` included).
RAISES = "raises-exception"


def tag_expected_errors(nb) -> dict:
    """Tag the answer and check cells of a released notebook ``raises-exception``.

    In a blank student notebook exactly those cells raise ``NotImplementedError`` by design;
    with the tag, ``pytest --nbval-lax`` passes on the release and still fails when any other
    cell (imports, simulations, worked examples) breaks.
    """
    for cell in cells(nb):
        if cell.cell_type == "code" and cell.role in ("answer", "grade"):
            tags = cell.raw.setdefault("metadata", {}).setdefault("tags", [])
            if RAISES not in tags:
                tags.append(RAISES)
    return nb


#: What the student copy holds besides ``notebooks/`` and ``lecture5/``.
PUBLISHED_FILES = ("README.md", "pyproject.toml", "constraints.txt", "run.py", "Makefile")


_REPO = re.compile(r"^[A-Za-z0-9](?:[A-Za-z0-9-]{0,38})/[A-Za-z0-9._-]{1,100}$")
#: The Binder badge's target in the course repository's README, and the note under it.
BADGE_PLACEHOLDER = "mybinder.org/v2/gh/OWNER/REPO/"
_BADGE_NOTE = re.compile(r"\n<!-- Replace OWNER/REPO[^\n]*-->")


def point_badge(readme: str, repo: str) -> str:
    r"""The README text with its Binder badge pointing at GitHub's ``repo`` (``OWNER/NAME``).

    Examples
    --------
    >>> text = "[![Binder](b.svg)](https://mybinder.org/v2/gh/OWNER/REPO/main?urlpath=lab)\n<!-- Replace OWNER/REPO x -->\n"
    >>> point_badge(text, "uni-ml/lecture5-students")
    '[![Binder](b.svg)](https://mybinder.org/v2/gh/uni-ml/lecture5-students/main?urlpath=lab)\n'
    >>> point_badge(text, "not a repo")
    Traceback (most recent call last):
    ...
    SystemExit: --repo must be GitHub's OWNER/NAME of the published copy (for example uni-ml/lecture5-students), not 'not a repo'
    """
    if not _REPO.match(repo or ""):
        raise SystemExit("--repo must be GitHub's OWNER/NAME of the published copy (for example "
                         f"uni-ml/lecture5-students), not {repo!r}")
    if BADGE_PLACEHOLDER not in readme:
        raise SystemExit("the README has no Binder badge to point (expected a link to "
                         f"https://{BADGE_PLACEHOLDER}main)")
    return _BADGE_NOTE.sub("", readme.replace(BADGE_PLACEHOLDER, f"mybinder.org/v2/gh/{repo}/"))


def publish(dest, verify: bool = True, repo: str | None = None) -> Path:
    """Write the copy students and the Binder badge use into the new folder ``dest``.

    It holds ``notebooks/`` (the release, tagged for nbval), ``lecture5/`` (the library, with
    ``release.json``, the chapter list of :mod:`lecture5.student.manifest` that a hand-in
    needs), ``binder/``, the README,
    ``pyproject.toml`` and the pins: no masters, no tests, no git history. ``dest`` must not
    exist yet or be empty: nothing is ever overwritten. ``verify`` first runs :func:`check`
    (notebooks/ up to date with the masters, no leak).
    """
    import json

    dest = Path(dest)
    if dest.exists() and (not dest.is_dir() or any(dest.iterdir())):
        raise SystemExit(f"{dest} exists and is not an empty folder: publish writes a new copy, "
                         "give a new folder")
    if repo is not None:
        point_badge((ROOT / "README.md").read_text(encoding="utf-8"), repo)   # refuse a bad --repo first
    problems = check() if verify else []
    if problems:
        raise SystemExit("notebooks/ is not a clean release of the masters; fix this first "
                         "(python3 run.py student):\n  " + "\n  ".join(problems))
    released = chapter_paths(NOTEBOOKS)
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "notebooks").mkdir()
    for path in released:
        write(tag_expected_errors(load(path)), dest / "notebooks" / path.name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".ipynb_checkpoints", "release.json")
    shutil.copytree(ROOT / "lecture5", dest / "lecture5", ignore=ignore)
    shutil.copytree(ROOT / "binder", dest / "binder", ignore=ignore, symlinks=False)
    for name in PUBLISHED_FILES:
        if (ROOT / name).exists():
            shutil.copy2(ROOT / name, dest / name)
    manifest = {"assignment": ASSIGNMENT, "chapters": chapters()}
    (dest / "lecture5" / MANIFEST.name).write_text(json.dumps(manifest, indent=1) + "\n", encoding="utf-8")
    if repo is not None and (dest / "README.md").exists():
        readme = dest / "README.md"
        readme.write_text(point_badge(readme.read_text(encoding="utf-8"), repo), encoding="utf-8")
    return dest


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m lecture5.course", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    rel = sub.add_parser("release", help="regenerate notebooks/ from the masters")
    rel.add_argument("--only", nargs="+", metavar="NN_name", help="release only these notebooks")
    sub.add_parser("check", help="fail if notebooks/ is stale or leaks solutions or hidden tests")
    sol = sub.add_parser("solutions", help="solution notebooks (masters without hidden tests) for students")
    sol.add_argument("out", nargs="?", type=Path, default=SOLUTIONS, help="folder (default build/solutions)")
    pub = sub.add_parser("publish", help="write the student copy (for students and the Binder badge)")
    pub.add_argument("dest", type=Path, help="a new (or empty) folder")
    pub.add_argument("--repo", metavar="OWNER/NAME", help="the GitHub repository the copy is published to: "
                                                          "the README's Binder badge points there")
    args = parser.parse_args(argv)
    if args.command == "solutions":
        for path in solutions(args.out):
            print(f"wrote {path}")
        return 0
    if args.command == "publish":
        dest = publish(args.dest, repo=args.repo)
        print(f"wrote the student copy to {dest}: {', '.join(sorted(p.name for p in dest.iterdir()))}")
        if args.repo is None:
            print("note: its README's Binder badge still points at OWNER/REPO; give --repo OWNER/NAME "
                  "(the repository you publish the copy to) to point it there")
        else:
            print(f"its README's Binder badge points at https://mybinder.org/v2/gh/{args.repo}/main")
        return 0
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

"""The course a run grades with: ``OUT/course`` from the masters, one copy per worker.

:func:`build_course` copies the masters into ``OUT/course/source/`` and runs nbgrader's
``generate_assignment`` there, so that the release and the gradebook know the
assignment; a stamp (the hash of the masters, the course config and the ``lecture5``
package) skips the build while none of them changed. :func:`worker_course` gives worker
``k`` its own copy, ``OUT/work/w<k>/``, with its own SQLite gradebook unless the run
shares one (``--db``).
"""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

from ..notebook import ASSIGNMENT
from .locks import DbSetupLock
from .pipeline import PipelineError, nbgrader_config
from .results import DbStore
from .settings import GradingSettings

__all__ = ["masters", "hash_files", "course_hash", "build_course", "worker_course", "remove_work"]

_STAMP = ".masters-sha256"
_PACKAGE = Path(__file__).resolve().parent.parent  # lecture5/


def masters(course: Path) -> list[Path]:
    """The course's master notebooks, ``source/lecture5/NN_name.ipynb``, in order."""
    return sorted((Path(course) / "source" / ASSIGNMENT).glob("[0-9][0-9]_*.ipynb"))


def hash_files(paths) -> str:
    """SHA-256 of each file's name and bytes, in the order given."""
    h = hashlib.sha256()
    for path in paths:
        h.update(path.name.encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


def course_hash(course: Path) -> str:
    """Of the masters, the course config and all of ``lecture5`` (pipeline, self-checks, library):
    a change to any of them can change a grade, so it grades everyone again."""
    config = Path(course) / "nbgrader_config.py"
    package = sorted(_PACKAGE.rglob("*.py"))
    return hash_files(masters(course) + ([config] if config.exists() else []) + package)


def build_course(course: Path, out: Path, db_url: str | None, settings: GradingSettings) -> tuple[Path, str]:
    """``OUT/course``: the masters and their release, the gradebook knows the assignment.

    Returns the folder and :func:`course_hash`. With a shared gradebook (``db_url``) it is
    built every run, under :class:`~lecture5.grading.locks.DbSetupLock`.
    """
    found = masters(course)
    if not found:
        raise SystemExit(f"lecture5-grade: no masters in {Path(course) / 'source' / ASSIGNMENT}")
    mhash = course_hash(course)
    tmpl = out / "course"
    stamp = tmpl / _STAMP
    if stamp.exists() and stamp.read_text() == mhash and (tmpl / "release" / ASSIGNMENT).exists() \
            and not db_url:
        return tmpl, mhash
    with DbSetupLock(db_url):
        if tmpl.exists():
            shutil.rmtree(tmpl)
        src = tmpl / "source" / ASSIGNMENT
        src.mkdir(parents=True)
        for m in found:
            shutil.copy(m, src / m.name)
        db = db_url or "sqlite:///" + str((tmpl / "gradebook.db").resolve())
        _generate_assignment(Path(course) / "nbgrader_config.py", tmpl, db, settings)
        if db_url:
            DbStore(db_url).close()  # create the results table once, under the lock
    stamp.write_text(mhash)
    return tmpl, mhash


def _generate_assignment(config_path: Path, root: Path, db: str, settings: GradingSettings) -> None:
    # nbgrader is imported when it is used: the grader checks first that it is installed
    from nbgrader.converters import GenerateAssignment
    from nbgrader.coursedir import CourseDirectory

    try:
        c = nbgrader_config(config_path, root, db, settings)
    except PipelineError as exc:
        raise SystemExit(f"lecture5-grade: {exc}")
    app = GenerateAssignment(coursedir=CourseDirectory(config=c), config=c)
    app.force = True
    app.create_assignment = True
    try:
        app.start()
    except Exception as exc:  # noqa: BLE001
        raise SystemExit(f"lecture5-grade: nbgrader generate_assignment failed: {exc}")


def worker_course(tmpl: Path, out: Path, k: int, mhash: str, db_url: str | None) -> tuple[Path, str]:
    """``OUT/work/w<k>``: worker ``k``'s copy of ``OUT/course``; ``(folder, gradebook URL)``."""
    root = out / "work" / f"w{k}"
    stamp = root / _STAMP
    if not (stamp.exists() and stamp.read_text() == mhash):
        if root.exists():
            shutil.rmtree(root)
        root.mkdir(parents=True)
        for step in ("source", "release"):
            shutil.copytree(tmpl / step, root / step)
        if not db_url:
            shutil.copy(tmpl / "gradebook.db", root / "gradebook.db")
        stamp.write_text(mhash)
    return root, db_url or "sqlite:///" + str((root / "gradebook.db").resolve())


def remove_work(out: Path, names: list[str]) -> None:
    """Remove ``OUT/work/<name>`` for each name, and ``OUT/work`` once it is empty."""
    for name in names:
        shutil.rmtree(out / "work" / name, ignore_errors=True)
    try:
        (out / "work").rmdir()
    except OSError:  # not empty, or not there
        pass

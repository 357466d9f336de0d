"""The chapter manifest: which notebooks the course has, in order, and the grade ids of each.

In the course's own repository the masters (``autograder/source/lecture5/``) say it; the
student copy has no masters and carries ``lecture5/release.json`` instead (written by
:func:`lecture5.course.publish`). The grade ids let the hand-in and the grader recognise a
chapter saved under another name (:mod:`lecture5.student.find`); they are no secret, every
released cell carries its own.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from ..notebook import ASSIGNMENT, grade_ids, load

__all__ = ["ROOT", "COURSE", "SOURCE", "NOTEBOOKS", "MANIFEST", "chapter_paths", "chapters",
           "chapter_specs"]

ROOT = Path(__file__).resolve().parent.parent.parent
#: The nbgrader course folder, and its masters (absent in the student copy).
COURSE = ROOT / "autograder"
SOURCE = COURSE / "source" / ASSIGNMENT
#: The released student notebooks (what Binder and ``run.py lab`` open).
NOTEBOOKS = ROOT / "notebooks"
#: The chapter list a student copy carries instead of the masters.
MANIFEST = ROOT / "lecture5" / "release.json"


def chapter_paths(folder) -> list[Path]:
    """The chapter notebooks ``NN_name.ipynb`` of ``folder``, in lecture order.

    >>> [p.name for p in chapter_paths(NOTEBOOKS)][:2]
    ['00_hallway.ipynb', '01_mdp_tuple.ipynb']
    """
    return sorted(Path(folder).glob("[0-9][0-9]_*.ipynb"))


def _listed(paths) -> list[dict]:
    return [{"file": p.name, "grade_ids": grade_ids(load(p))} for p in paths]


def chapters() -> list[dict]:
    """The course's chapters, in order: ``[{"file": "00_hallway.ipynb", "grade_ids": [...]}]``.

    From the masters where they are (the course's own repository), else from the manifest
    ``lecture5/release.json`` of the student copy, else from ``notebooks/``. The grade ids
    (of every nbgrader cell) are the same in master and release.

    Examples
    --------
    >>> [c["file"] for c in chapters()][:2]
    ['00_hallway.ipynb', '01_mdp_tuple.ipynb']
    >>> "test-return" in chapters()[3]["grade_ids"]
    True
    """
    masters = chapter_paths(SOURCE)
    if masters:
        return _listed(masters)
    if MANIFEST.exists():
        return json.loads(MANIFEST.read_text(encoding="utf-8"))["chapters"]
    return _listed(chapter_paths(NOTEBOOKS))


def chapter_specs(given=None) -> list[dict]:
    """``given`` chapters as the manifest writes them (default: the course's :func:`chapters`).

    A chapter may be given as a file name (``"03_return.ipynb"``, ``"03_return"``), which
    carries no grade ids, or as a dict with ``file`` and ``grade_ids``.

    Examples
    --------
    >>> chapter_specs(["03_return", {"file": "05_bellman.ipynb", "grade_ids": ("ex-backup",)}])
    [{'file': '03_return.ipynb', 'grade_ids': []}, {'file': '05_bellman.ipynb', 'grade_ids': ['ex-backup']}]
    """
    if given is None:
        return chapters()
    out = []
    for ch in given:
        if isinstance(ch, (str, os.PathLike)):
            name = Path(ch).name
            out.append({"file": name if name.endswith(".ipynb") else f"{name}.ipynb", "grade_ids": []})
        else:
            out.append({"file": ch["file"], "grade_ids": list(ch.get("grade_ids", []))})
    return out

"""Which of a student's files holds which chapter: the one chapter matcher, and the hand-in's
discovery of the chapter notebooks in a folder.

The folder is :func:`notebook_folder`'s (given, else the running notebook's); the rule
(:func:`match_chapters`), the same for the hand-in and for the grader's intake
(:func:`lecture5.grading.intake.plan_student`):

1. **exact name**: ``03_return.ipynb`` is chapter ``03_return``, whatever it holds;
2. **content**: any other notebook holds the chapter whose nbgrader grade ids it carries
   most of, if exactly one chapter has that most (the content is the truth:
   ``04_values-Copy1.ipynb`` that holds chapter 3's cells is chapter 3);
3. **name**: a file whose content says nothing (unreadable, no grade ids, or a tie) holds
   the chapter whose name is part of its own (``03_return (1).ipynb``, ``Copy of
   03_return.ipynb``; the longest such name if several are).

A chapter with an exact file uses it; else the first of the files that hold it, those
matched by content before those matched by name, each in the caller's order (the hand-in:
newest first). Every other file that holds a chapter is a copy, and a file that holds none
is an extra.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping

from ..notebook import grade_ids, read_notebook

__all__ = ["EXACT", "CONTENT", "NAME", "Match", "holder", "match_chapters", "Found", "find_chapters",
           "notebook_folder"]

#: How a file was matched to its chapter.
EXACT, CONTENT, NAME = "exact name", "content", "name"


@dataclass
class Match:
    """What a student's files hold, keyed by chapter file (``03_return.ipynb``)."""

    use: dict[str, str] = field(default_factory=dict)          # chapter -> the file that stands for it
    how: dict[str, str] = field(default_factory=dict)          # chapter -> EXACT, CONTENT or NAME
    copies: dict[str, list[str]] = field(default_factory=dict)  # chapter -> other files holding it, unused
    extra: list[str] = field(default_factory=list)             # files that hold no chapter
    missing: list[str] = field(default_factory=list)           # chapters no file stands for

    @property
    def renamed(self) -> dict[str, str]:
        """``{chapter: file}`` for each chapter that stands under another name."""
        return {ch: name for ch, name in self.use.items() if self.how[ch] != EXACT}


def holder(name: str, nb, chapters: Mapping[str, Iterable[str]]) -> tuple[str | None, str | None]:
    """``(chapter, CONTENT or NAME)`` that the file ``name`` (its notebook ``nb``, or None if it
    is unreadable) holds by rules 2 and 3 of the module's rule; ``(None, None)`` if none.

    Examples
    --------
    >>> chapters = {"03_return.ipynb": ["ex-return"], "04_values.ipynb": ["ex-values"]}
    >>> three = {"cells": [{"cell_type": "code", "source": "",
    ...                     "metadata": {"nbgrader": {"grade_id": "ex-return", "solution": True}}}]}
    >>> holder("04_values-Copy1.ipynb", three, chapters)
    ('03_return.ipynb', 'content')
    >>> holder("04_values-Copy1.ipynb", None, chapters), holder("notes.ipynb", None, chapters)
    (('04_values.ipynb', 'name'), (None, None))
    """
    if nb is not None:
        ids = set(grade_ids(nb))
        overlap = {ch: len(ids & set(wanted)) for ch, wanted in chapters.items()}
        best = max(overlap.values(), default=0)
        hits = [ch for ch, n in overlap.items() if n == best]
        if best and len(hits) == 1:
            return hits[0], CONTENT
    stem = Path(name).stem
    named = sorted((ch for ch in chapters if Path(ch).stem in stem), key=lambda ch: -len(Path(ch).stem))
    if named and (len(named) == 1 or len(Path(named[0]).stem) > len(Path(named[1]).stem)):
        return named[0], NAME
    return None, None


def match_chapters(files: Mapping[str, object], chapters: Mapping[str, Iterable[str]]) -> Match:
    """Match ``files`` (``{file name: its notebook, or None if unreadable}``, in the order of
    preference) to ``chapters`` (``{chapter file: its grade ids}``, in course order).

    Examples
    --------
    >>> chapters = {"03_return.ipynb": ["ex-return"], "04_values.ipynb": ["ex-values"]}
    >>> three = {"cells": [{"cell_type": "code", "source": "",
    ...                     "metadata": {"nbgrader": {"grade_id": "ex-return", "solution": True}}}]}
    >>> m = match_chapters({"04_values-Copy1.ipynb": three, "notes.ipynb": None}, chapters)
    >>> m.use, m.how, m.extra, m.missing
    ({'03_return.ipynb': '04_values-Copy1.ipynb'}, {'03_return.ipynb': 'content'}, ['notes.ipynb'], ['04_values.ipynb'])
    >>> m = match_chapters({"03_return.ipynb": None, "03_return (1).ipynb": three}, chapters)
    >>> m.use, m.copies["03_return.ipynb"], m.renamed
    ({'03_return.ipynb': '03_return.ipynb'}, ['03_return (1).ipynb'], {})
    """
    match = Match(copies={ch: [] for ch in chapters})
    for ch in chapters:
        if ch in files:
            match.use[ch], match.how[ch] = ch, EXACT
    held: dict[str, list[tuple[str, str]]] = {}
    for name, nb in files.items():
        if name in chapters:
            continue
        ch, how = holder(name, nb, chapters)
        if ch is None:
            match.extra.append(name)
        else:
            held.setdefault(ch, []).append((how, name))
    for ch in chapters:
        ranked = sorted(held.get(ch, []), key=lambda pair: pair[0] != CONTENT)  # stable: caller's order
        if ranked and ch not in match.use:
            (match.how[ch], match.use[ch]), ranked = ranked[0], ranked[1:]
        match.copies[ch] = [name for _, name in ranked]
    match.missing = [ch for ch in chapters if ch not in match.use]
    return match


@dataclass
class Found:
    """The chapter notebooks of a folder: ``paths`` of the files to hand in per chapter file,
    ``renamed`` (the other name a chapter was saved as) and ``warnings`` for the student."""

    paths: dict[str, Path]
    renamed: dict[str, str]
    warnings: list[str]


def _listed(names: list[str], verb: str = "hold") -> str:
    """``'a.ipynb' holds`` or ``'a.ipynb', 'b.ipynb' hold``."""
    return ", ".join(repr(name) for name in names) + f" {verb}{'s' if len(names) == 1 else ''}"


def _warning(ch: str, match: Match, folder: Path) -> str | None:
    """What the student should know about chapter ``ch``, or None if its file is where it should be."""
    stem, copies = Path(ch).stem, match.copies[ch]
    if ch not in match.use:
        return (f"{ch} is missing from {folder}: save it there under this name (File ▸ Save Notebook), "
                "or it is handed in without this chapter")
    if match.how[ch] == EXACT:
        if not copies:
            return None
        return (f"{_listed(copies, 'also hold')} chapter {stem}: not handed in; only {ch} is. Copy your work "
                f"into {ch} if that is the version you mean")
    text = (f"{ch} is missing, but {match.use[ch]!r} holds chapter {stem}: it is handed in under its own "
            f"name; rename it to {ch} to be safe")
    return text + (f" ({_listed(copies)} it too, and {'is' if len(copies) == 1 else 'are'} not handed in)"
                   if copies else "")


def find_chapters(folder: Path, chapters: list[dict]) -> Found:
    """The chapter notebooks (``chapters`` as :func:`lecture5.student.manifest.chapter_specs`
    gives them) saved in ``folder``, matched by :func:`match_chapters`, newest file first."""
    folder = Path(folder)
    names = {ch["file"] for ch in chapters}
    paths = sorted((p for p in folder.glob("*.ipynb") if p.is_file()), key=lambda p: (-p.stat().st_mtime, p.name))
    files = {p.name: None if p.name in names else read_notebook(p.read_bytes())[0] for p in paths}
    match = match_chapters(files, {ch["file"]: ch["grade_ids"] for ch in chapters})
    warnings = [w for ch in chapters if (w := _warning(ch["file"], match, folder))]
    return Found({ch: folder / name for ch, name in match.use.items()}, match.renamed, warnings)


def notebook_folder(folder=None) -> Path:
    """``folder``, else the folder of the running notebook (the kernel's), else the current one."""
    if folder is not None:
        path = Path(folder).expanduser()
        if not path.is_dir():
            raise ValueError(f"handin: {folder!r} is not a folder; give the folder that holds your "
                             "chapter notebooks (00_hallway.ipynb …)")
        return path.resolve()
    session = os.environ.get("JPY_SESSION_NAME")  # the notebook's path, set by jupyter_server
    if session and Path(session).is_file():
        return Path(session).resolve().parent
    return Path.cwd().resolve()

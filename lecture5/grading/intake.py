"""From whatever the TA downloaded to one plan per student.

SUBMISSIONS may be

* a folder with one subfolder per student: ``alice/03_return.ipynb`` (nested folders
  inside a student's folder are searched too);
* a folder of loose notebooks named by student, ``<student>_<file>.ipynb``, for example
  ``alice_03_return.ipynb`` (the default pattern :data:`DEFAULT_REGEXP`; an LMS that names
  files differently needs ``--regexp``);
* a ``.zip`` of either (an LMS download). Zip names are matched with nbgrader's
  ``FileNameCollectorPlugin``, the collector behind ``nbgrader zip_collect``;
* hand-in zips, ``lecture5-handin-<name>.zip`` as ``l5.handin()`` writes them, one per
  student: loose in the folder, in a student's subfolder, inside an LMS zip (which may
  prefix them, ``<student>_…_lecture5-handin-<name>.zip``), or given as SUBMISSIONS itself.
  A zip in a student's subfolder belongs to that student; a loose one to the student its
  name matches with the regexp (the LMS's prefix), else to its hand-in ``<name>``.

Each student's files are then matched to the released notebooks by the course's one chapter
matcher, the hand-in's too (:func:`lecture5.student.find.match_chapters`): by exact name
first, then by content (the nbgrader cell ids a released notebook carries), then by name
(``03_return (1).ipynb``). Files that are not notebooks are named, never guessed.
"""

from __future__ import annotations

import hashlib
import re
import shutil
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from ..notebook import grade_ids, read_notebook
from ..personal import LOGIN_FILE
from ..student.find import match_chapters
from ..student.names import handin_student, safe_name

__all__ = ["DEFAULT_REGEXP", "Submission", "NotebookPlan", "gather", "plan_student",
           "safe_student_id", "read_notebook"]

#: Loose files and zip entries: ``<student>_<file>``; a student id has no underscore.
DEFAULT_REGEXP = r"^(?:.*/)?(?P<student_id>[^/_]+)_(?P<file_id>[^/]+)$"

_SKIP = re.compile(r"(^|/)(\.ipynb_checkpoints|__MACOSX|\.)")


class IntakeError(ValueError):
    """SUBMISSIONS cannot be read as a batch."""


def safe_student_id(raw: str) -> str:
    """A student id usable as a folder name: ``Doe, Jane`` → ``Doe-Jane``.

    Examples
    --------
    >>> safe_student_id("Doe, Jane")
    'Doe-Jane'
    >>> safe_student_id("bob.smith@uni"), safe_student_id("Zoë")
    ('bob.smith@uni', 'Zoe')
    """
    sid = safe_name(raw)
    if not sid:
        raise IntakeError(f"cannot make a student id of {raw!r}")
    return sid


@dataclass
class Submission:
    """One student's raw files: ``{relative name: bytes}``."""

    student: str
    files: dict[str, bytes] = field(default_factory=dict)
    raw_names: set[str] = field(default_factory=set)

    def fingerprint(self) -> str:
        h = hashlib.sha256()
        for name in sorted(self.files):
            h.update(name.encode() + b"\0" + hashlib.sha256(self.files[name]).digest())
        return h.hexdigest()


def _add(batch: dict, raw_student: str, name: str, data: bytes) -> None:
    sid = safe_student_id(raw_student)
    sub = batch.setdefault(sid, Submission(sid))
    sub.raw_names.add(raw_student)
    if len(sub.raw_names) > 1:
        raise IntakeError(f"student ids {sorted(sub.raw_names)} collide as {sid!r}")
    key = name
    n = 1
    while key in sub.files and sub.files[key] != data:
        n += 1
        key = f"{Path(name).stem} [{n}]{Path(name).suffix}"
    sub.files[key] = data


def _collector(regexp: str, valid_ext=(".ipynb",)):
    from nbgrader.plugins.zipcollect import FileNameCollectorPlugin

    plugin = FileNameCollectorPlugin(named_regexp=regexp, valid_ext=list(valid_ext))
    return plugin


def _zip_student(name: str, collector) -> str:
    """Whose a loose zip is: a hand-in zip's own ``<name>``, else the LMS's prefix (the
    regexp's ``student_id``), else the zip's stem."""
    own = handin_student(name)
    info = None if own else collector.collect(name)
    if own:
        return own
    if info and info.get("student_id"):
        return info["student_id"]
    return Path(name).stem


def _expand_zips(entries, collector, warnings) -> list[tuple[str, bytes]]:
    """Every ``.zip`` entry replaced by its files, as ``<student>/<file>``: a zip in a
    student's folder is that student's; a loose one is :func:`_zip_student`'s."""
    out = []
    for name, data in entries:
        if not name.lower().endswith(".zip"):
            out.append((name, data))
            continue
        inner = _unzip(data)
        if inner is None:
            warnings.append(f"ignored {name!r}: it is named .zip but is not a zip file")
            continue
        student = name.split("/", 1)[0] if "/" in name else _zip_student(name, collector)
        if not inner:
            warnings.append(f"{name!r} holds no files")
        out += [(f"{student}/{inner_name}", inner_data) for inner_name, inner_data in inner]
    return out


def _unzip(data: bytes) -> list[tuple[str, bytes]] | None:
    """The files of a zip (``bytes``) by their base names, or None if it is no zip. Folders,
    ``..`` entries and checkpoint or macOS folders are skipped."""
    if not zipfile.is_zipfile(_BytesFile(data)):
        return None
    out = []
    with zipfile.ZipFile(_BytesFile(data)) as zf:
        for info in zf.infolist():
            name = info.filename.replace("\\", "/")
            if info.is_dir() or ".." in name.split("/") or _SKIP.search(name):
                continue
            out.append((Path(name).name, zf.read(info)))
    return out


def gather(path: Path, regexp: str = DEFAULT_REGEXP, notebooks=()) -> tuple[dict[str, Submission], list[str]]:
    """Read SUBMISSIONS; return ``({student: Submission}, [warnings])``.

    ``notebooks``: the released file names; a single top folder holding them is one
    student's folder, never a wrapper of loose files.
    """
    notebooks = set(notebooks)
    path = Path(path)
    warnings: list[str] = []
    batch: dict[str, Submission] = {}
    collector = _collector(regexp)
    zips = _collector(regexp, valid_ext=(".zip",))
    if path.is_file() and zipfile.is_zipfile(path) and handin_student(path.name):
        entries = [(path.name, path.read_bytes())]  # one student's hand-in zip
    elif path.is_file() and zipfile.is_zipfile(path):
        entries = _zip_entries(path)
    elif path.is_dir():
        entries = [(p.relative_to(path).as_posix(), p.read_bytes())
                   for p in sorted(path.rglob("*")) if p.is_file()]
    else:
        raise IntakeError(f"{path} is neither a folder nor a zip file")
    entries = [(n, d) for n, d in entries if not _SKIP.search(n)]
    # A zip that wraps everything in one top folder ("submissions/…"): look inside it.
    tops = {n.split("/", 1)[0] for n, _ in entries}
    if len(tops) == 1 and entries and all("/" in n for n, _ in entries):
        top = tops.pop() + "/"
        inner = [(n[len(top):], d) for n, d in entries]
        loose = [_loose_student(n, collector, zips) if "/" not in n else None for n, _ in inner]
        if any("/" in n for n, _ in inner) or (
                all(loose) and len(set(loose)) >= 2 and not any(n in notebooks for n, _ in inner)):
            entries = inner
    entries = _expand_zips(entries, zips, warnings)
    for name, data in entries:
        if "/" in name:
            student, rest = name.split("/", 1)
            _add(batch, student, Path(rest).name, data)
            continue
        if not name.endswith(".ipynb"):
            warnings.append(f"ignored {name!r}: not a notebook and not in a student folder")
            continue
        info = collector.collect(name)
        if not info or not info.get("student_id") or not info.get("file_id"):
            warnings.append(f"ignored {name!r}: its name does not match {regexp!r}")
            continue
        _add(batch, info["student_id"], Path(info["file_id"]).name, data)
    return batch, warnings


def _loose_student(name: str, collector, zips) -> str | None:
    """The student a loose file names (a notebook by the regexp, a zip as :func:`_zip_student`)."""
    if name.lower().endswith(".zip"):
        return handin_student(name) or (zips.collect(name) or {}).get("student_id")
    return (collector._match(name) or {}).get("student_id")


def _zip_entries(path: Path) -> list[tuple[str, bytes]]:
    out = []
    with zipfile.ZipFile(path) as zf:
        for info in zf.infolist():
            if info.is_dir():
                continue
            name = info.filename.replace("\\", "/")
            parts = [p for p in name.split("/") if p not in ("", ".")]
            if any(p == ".." for p in parts) or name.startswith("/"):
                continue  # never trust paths in an archive
            # a student's upload that is itself a zip (an LMS zips each upload again, or a
            # hand-in zip) stays one entry here: _expand_zips opens it
            out.append(("/".join(parts), zf.read(info)))
    return out


def _BytesFile(data: bytes):
    import io

    return io.BytesIO(data)


@dataclass
class NotebookPlan:
    """What to grade for one student."""

    use: dict[str, tuple[str, bytes]] = field(default_factory=dict)  # stem -> (file, bytes)
    unreadable: dict[str, str] = field(default_factory=dict)         # stem -> reason
    missing: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)                   # problems worth naming
    renamed: dict[str, str] = field(default_factory=dict)            # stem -> file
    login: str = ""                                                  # the hand-in's login file, if any


def plan_student(sub: Submission, released: dict[str, dict]) -> NotebookPlan:
    """Match a student's files to the released notebooks ``{stem: released nb}``.

    The match is :func:`lecture5.student.find.match_chapters`'s (the hand-in shows the same);
    a chapter that stands under another name, and every file left over, are named in ``notes``.
    """
    plan = NotebookPlan()
    if LOGIN_FILE in sub.files:
        lines = sub.files[LOGIN_FILE].decode("utf-8", "replace").splitlines()
        plan.login = next((ln.strip() for ln in lines if ln.strip() and not ln.lstrip().startswith("#")), "")[:200]
    parsed = {name: read_notebook(data) if name.endswith(".ipynb") else (None, "is not a notebook file")
              for name, data in sorted(sub.files.items())}
    match = match_chapters({name: nb for name, (nb, _) in parsed.items()},
                           {f"{stem}.ipynb": grade_ids(nb) for stem, nb in released.items()})
    for stem in released:
        name = match.use.get(f"{stem}.ipynb")
        if name is None:
            plan.missing.append(stem)
            continue
        nb, reason = parsed[name]
        exact = name == f"{stem}.ipynb"
        if nb is None:
            plan.unreadable[stem] = f"{name} {reason}" if exact else f"{name} (submitted for {stem}) {reason}"
            continue
        plan.use[stem] = (name, sub.files[name])
        if not exact:
            plan.renamed[stem] = name
            plan.notes.append(f"{stem} was submitted as {name!r}, graded as {stem}.ipynb")
    left = {name: "not a notebook" if parsed[name][0] is None else "matches no released notebook"
            for name in match.extra if name != LOGIN_FILE}   # the hand-in's login file is read, not graded
    for chapter, copies in match.copies.items():
        left.update({name: f"another copy of {Path(chapter).stem}; {match.use[chapter]!r} stands for it"
                     for name in copies})
    plan.notes += [f"extra file {name!r} ignored ({why})" for name, why in sorted(left.items())]
    return plan


def keep_original(sub: Submission, originals: Path) -> Path:
    """Store an untouched, read-only copy of a student's files; never overwrite one."""
    dest = Path(originals) / sub.student / sub.fingerprint()[:16]
    if dest.exists():
        return dest
    tmp = dest.with_name(dest.name + ".partial")
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir(parents=True)
    for name, data in sub.files.items():
        target = tmp / name
        target.write_bytes(data)
        target.chmod(0o444)
    tmp.rename(dest)
    return dest

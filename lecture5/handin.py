"""Hand in: the saved chapter notebooks, their self-checks run once more, one zip to upload.

``l5.handin()`` (in a notebook) and ``python3 run.py handin`` (in a terminal) do the same:

1. find the chapter notebooks of the course in the folder, as they are *saved on disk*
   (warn about a missing chapter, and about a chapter that was saved under another name);
2. run each one from the top in a fresh kernel (nbclient), with a progress bar, and read
   what its visible self-checks said;
3. print a progress table: every exercise *passed*, *not yet* or *not tried*, and when each
   file was last saved;
4. write ``lecture5-handin-<name>.zip`` next to the notebooks, holding the files under their
   original names; on Binder, offer it as a download link.

The table only re-runs what the student already has: the cells of the student's own
notebooks. A check cell whose source still holds a hidden-test region (a master, say) runs
without it, so the table can never show more than the self-checks do.

How an exercise's state is read from its check cell (the grade cell right below its answer):

* **not tried**: the answer cell or the check cell raised ``NotImplementedError`` (the blank
  stub ``raise NotImplementedError()``, or the check's ``require`` of an answer still ``None``);
* **passed**: the check cell ran to its end without an error (it printed ``✔ … passed.``);
* **not yet**: the check cell raised anything else: a hint (``CheckFailed``), a crash of the
  student's code, a timeout, or it never ran because the kernel died first.

Nothing here imports nbgrader (students do not have it); nbclient, nbformat and tqdm are
imported on first use.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import getpass
import html
import os
import re
import sys
import tempfile
import time
import unicodedata
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["handin", "check_progress", "Exercise", "ChapterProgress", "Progress", "zip_name",
           "handin_student", "ZIP_PREFIX", "PASSED", "NOT_YET", "NOT_TRIED", "main"]

#: The hand-in zip is ``lecture5-handin-<name>.zip``; the grader reads ``<name>`` back.
ZIP_PREFIX = "lecture5-handin-"
_ZIP_NAME = re.compile(r"^lecture5-handin-(?P<student>.+)\.zip$", re.IGNORECASE)

PASSED, NOT_YET, NOT_TRIED = "passed", "not yet", "not tried"

#: Set in the kernels handin starts: a chapter's own ``l5.handin()`` cell then does nothing.
RUNNING = "LECTURE5_HANDIN_RUNNING"

#: User names that say nothing about who the student is (Binder's, a container's).
_ANONYMOUS = {"jovyan", "root", "user", "student", "runner", "nobody", "ubuntu", "admin"}
_SAFE = re.compile(r"[^A-Za-z0-9._@+-]+")
_HEADING = re.compile(r"\*\*((?:Exercise|Question|Prediction|Self-test)\s[^*(]*\(\d+ points?\))")


def safe_name(raw: str) -> str:
    """A student's name or id as the course writes it into file and folder names: accents
    dropped (ë → e), other characters than ASCII letters, digits and ``._@+-`` turned into
    ``-``; the grader names students by the same rule.

    Examples
    --------
    >>> safe_name(" Zoë O'Brien "), safe_name("Doe, Jane"), safe_name("bob.smith@uni")
    ('Zoe-O-Brien', 'Doe-Jane', 'bob.smith@uni')
    >>> safe_name("  ")
    ''
    """
    plain = "".join(c for c in unicodedata.normalize("NFKD", str(raw)) if not unicodedata.combining(c))
    return _SAFE.sub("-", plain.strip()).strip("-.")


def zip_name(name: str) -> str:
    """The hand-in file name for ``name``, written by :func:`safe_name`.

    Examples
    --------
    >>> zip_name("jdoe")
    'lecture5-handin-jdoe.zip'
    >>> zip_name(" Zoë O'Brien ")
    'lecture5-handin-Zoe-O-Brien.zip'
    >>> zip_name("  ")
    Traceback (most recent call last):
    ...
    ValueError: a hand-in name needs at least one letter or digit, got '  '
    """
    safe = safe_name(name)
    if not safe:
        raise ValueError(f"a hand-in name needs at least one letter or digit, got {name!r}")
    return f"{ZIP_PREFIX}{safe}.zip"


def handin_student(filename: str) -> str | None:
    """The ``<name>`` of a ``lecture5-handin-<name>.zip`` file name (any folder), else None.

    >>> handin_student("downloads/lecture5-handin-jdoe.zip"), handin_student("notes.zip")
    ('jdoe', None)
    """
    m = _ZIP_NAME.match(Path(filename).name)
    return m["student"] if m else None


# --------------------------------------------------------------------------- the course's chapters

def _chapters(chapters=None) -> list[dict]:
    """``[{"file": "03_return.ipynb", "grade_ids": [...]}]`` of the course (or as given)."""
    if chapters is None:
        from .course import chapters as course_chapters

        return course_chapters()
    out = []
    for ch in chapters:
        if isinstance(ch, (str, os.PathLike)):
            out.append({"file": Path(ch).name if str(ch).endswith(".ipynb") else f"{ch}.ipynb",
                        "grade_ids": []})
        else:
            out.append({"file": ch["file"], "grade_ids": list(ch.get("grade_ids", []))})
    return out


def _read_json(path: Path):
    import json

    try:
        nb = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        return None, f"cannot be read as a notebook ({type(exc).__name__})"
    if not isinstance(nb, dict) or not isinstance(nb.get("cells"), list):
        return None, "is not a notebook (no cells)"
    return nb, None


def _grade_ids(nb) -> set[str]:
    from .notebook import cells

    return {c.grade_id for c in cells(nb) if c.grade_id}


def _find_files(folder: Path, chapters: list[dict]) -> tuple[dict[str, Path], dict[str, str], list[str]]:
    """``({chapter file: path to hand in}, {chapter file: the other name it was saved as}, [warnings])``."""
    found: dict[str, Path] = {}
    renamed: dict[str, str] = {}
    warnings: list[str] = []
    for ch in chapters:
        if (folder / ch["file"]).is_file():
            found[ch["file"]] = folder / ch["file"]
    names = {ch["file"] for ch in chapters}
    others = sorted(p for p in folder.glob("*.ipynb") if p.is_file() and p.name not in names)
    parsed = {p: _read_json(p)[0] for p in others}
    # a file named after a chapter ("03_return (1)", "Copy of 03_return") is that chapter's;
    # any other notebook is the chapter whose cell ids it carries most of
    by_name = {p: [ch["file"] for ch in chapters if Path(ch["file"]).stem in p.stem] for p in others}
    owner: dict[Path, str] = {p: names[0] for p, names in by_name.items() if len(names) == 1}
    for p in others:
        if p in owner or parsed[p] is None:
            continue
        ids = _grade_ids(parsed[p])
        overlap = {ch["file"]: len(ids & set(ch["grade_ids"])) for ch in chapters}
        best = max(overlap.values(), default=0)
        hits = [f for f, n in overlap.items() if n == best]
        if best and len(hits) == 1:
            owner[p] = hits[0]
    for ch in chapters:
        stem = Path(ch["file"]).stem
        candidates = [p for p in others if owner.get(p) == ch["file"]]
        if not candidates:
            if ch["file"] not in found:
                warnings.append(f"{ch['file']} is missing from {folder}: save it there under this name "
                                "(File ▸ Save Notebook), or it is handed in without this chapter")
            continue
        candidates.sort(key=lambda p: p.stat().st_mtime, reverse=True)
        listed = ", ".join(repr(p.name) for p in candidates)
        if ch["file"] in found:
            warnings.append(f"{listed} also hold{'s' if len(candidates) == 1 else ''} chapter {stem}: "
                            f"not handed in; only {ch['file']} is. Copy your work into {ch['file']} "
                            "if that is the version you mean")
            continue
        use = candidates[0]
        found[ch["file"]] = use
        renamed[ch["file"]] = use.name
        more = f" (the newest of {listed})" if len(candidates) > 1 else ""
        warnings.append(f"{ch['file']} is missing, but {use.name!r}{more} holds chapter {stem}: it is "
                        f"handed in under its own name; rename it to {ch['file']} to be safe")
    return found, renamed, warnings


# --------------------------------------------------------------------------- running the self-checks

@dataclass
class Exercise:
    """One exercise: its heading (``Exercise 3.2 (3 points)``), its check cell's grade id, its state."""

    label: str
    grade_id: str
    points: float
    state: str = NOT_YET
    note: str = ""


@dataclass
class ChapterProgress:
    """One chapter file: where it was found, when it was saved, its exercises."""

    file: str
    path: Path | None = None
    saved: float | None = None
    exercises: list[Exercise] = field(default_factory=list)
    problem: str = ""            # missing, unreadable, the kernel died ...
    saved_as: str | None = None  # the other name it was handed in under

    def count(self, state: str) -> int:
        return sum(e.state == state for e in self.exercises)


@dataclass
class Progress:
    """Every chapter's progress, and the warnings about the folder."""

    folder: Path
    chapters: list[ChapterProgress]
    warnings: list[str] = field(default_factory=list)

    def count(self, state: str) -> int:
        return sum(ch.count(state) for ch in self.chapters)

    def table(self, now: float | None = None) -> str:
        """The progress table as text."""
        return _table(self, time.time() if now is None else now)


def _exercises(nb) -> list[tuple[int, list[int], Exercise]]:
    """``(check cell index, answer cell indices, Exercise)`` per grade cell of ``nb``."""
    from .notebook import ANSWER, GRADE, cells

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


def _visible(source: str) -> str:
    """A check cell's source without any hidden-test region (student notebooks have none)."""
    from .notebook import HIDDEN, MARKERS, visible_lines

    if MARKERS[HIDDEN][0] not in source:
        return source
    return "\n".join(visible_lines(source))


def _errors(cell) -> list[str]:
    return [o.get("ename", "") for o in cell.get("outputs", []) if o.get("output_type") == "error"]


def _kernel_env() -> dict:
    env = dict(os.environ)
    env[RUNNING] = "1"
    # The widgets' own switch (lecture5.widgets.show): no simulation is built, as under nbgrader.
    env.setdefault("NBGRADER_EXECUTION", "validate")
    return env


def _run_chapter(ch: ChapterProgress, nb: dict, timeout: float, bar) -> None:
    """Run ``nb`` (its check cells without hidden regions) top to bottom; set each exercise's state."""
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import DeadKernelError

    exercises = _exercises(nb)
    ch.exercises = [e for _, _, e in exercises]
    try:
        node = nbformat.reads(ch.path.read_text(encoding="utf-8"), as_version=4)
    except Exception as exc:  # noqa: BLE001 - a broken file is named, the others still run
        ch.problem = f"{ch.path.name} cannot be read by nbformat ({type(exc).__name__})"
        for e in ch.exercises:
            e.note = "not run (see the problem above)"
        return
    for index, _, _ in exercises:
        node.cells[index].source = _visible(node.cells[index].source)
    for cell in node.cells:
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    code_cells = sum(c.cell_type == "code" for c in node.cells)

    ticks = [0]

    def executed(cell, cell_index, execute_reply):  # nbclient hook, one tick per code cell
        ticks[0] += 1
        if bar is not None:
            bar.update(1)

    client = NotebookClient(node, timeout=timeout, interrupt_on_timeout=True, allow_errors=True,
                            kernel_name=(nb.get("metadata", {}).get("kernelspec") or {}).get("name", "python3"),
                            resources={"metadata": {"path": str(ch.path.parent)}},
                            on_cell_executed=executed, record_timing=False)
    try:
        client.execute(env=_kernel_env())
    except DeadKernelError:
        ch.problem = "the kernel died while running this notebook (later cells did not run)"
    except Exception as exc:  # noqa: BLE001 - one chapter's trouble never stops the hand-in
        ch.problem = f"could not run this notebook: {type(exc).__name__}: {exc}"
    finally:
        if bar is not None and ticks[0] < code_cells:
            bar.update(code_cells - ticks[0])  # the cells a dead kernel never ran
    for index, answers, exercise in exercises:
        cell = node.cells[index]
        check_errors = _errors(cell)
        answer_errors = [e for a in answers for e in _errors(node.cells[a])]
        if cell.get("execution_count") is None and not check_errors:
            exercise.state, exercise.note = NOT_YET, "not run (see the problem above)"
        elif "NotImplementedError" in check_errors or "NotImplementedError" in answer_errors:
            exercise.state = NOT_TRIED
        elif not check_errors:
            exercise.state = PASSED
        else:
            exercise.state = NOT_YET
            name = check_errors[0]
            if "KeyboardInterrupt" in answer_errors:
                exercise.note = f"the answer cell was stopped after {timeout:g} s (an endless loop?)"
            elif name == "KeyboardInterrupt":
                exercise.note = f"stopped after {timeout:g} s (an endless loop?)"
            elif name not in ("CheckFailed", "AssertionError"):
                exercise.note = f"the check raised {name}"


def check_progress(folder=None, *, chapters=None, timeout: float = 60, progress_bar: bool = True) -> Progress:
    """Run the self-checks of every saved chapter notebook in ``folder``; the :class:`Progress`.

    ``chapters`` (default: the course's) lists the chapter files, or dicts with ``file`` and
    ``grade_ids`` (used to recognise a chapter saved under another name). ``timeout`` is
    per cell: a cell that runs longer is interrupted and the rest of the notebook still runs.
    """
    folder = _folder(folder)
    specs = _chapters(chapters)
    if not specs:
        raise ValueError("the course lists no chapter notebooks: nothing to hand in")
    found, renamed, warnings = _find_files(folder, specs)
    progress = Progress(folder, [ChapterProgress(s["file"]) for s in specs], warnings)
    todo = []
    for ch in progress.chapters:
        path = found.get(ch.file)
        if path is None:
            ch.problem = "missing"
            continue
        ch.path, ch.saved, ch.saved_as = path, path.stat().st_mtime, renamed.get(ch.file)
        nb, why = _read_json(path)
        if nb is None:
            ch.problem = f"{path.name} {why}"
            warnings.append(f"{path.name} {why}: it is handed in as it is, but cannot be graded")
            continue
        todo.append((ch, nb))
    total = sum(sum(c.get("cell_type") == "code" for c in nb["cells"]) for _, nb in todo)
    bar = _progress_bar(total) if progress_bar and total else None
    try:
        for ch, nb in todo:
            if bar is not None:
                bar.set_description(Path(ch.file).stem)
            _run_chapter(ch, nb, timeout, bar)
    finally:
        if bar is not None:
            bar.close()
    return progress


def _progress_bar(total: int):
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover - tqdm is a dependency of the course package
        return None
    return tqdm(total=total, unit="cell", desc="self-checks", leave=False)


# --------------------------------------------------------------------------- the table

def _ago(seconds: float) -> str:
    if seconds < 90:
        return "just now"
    if seconds < 90 * 60:
        return f"{round(seconds / 60)} min ago"
    if seconds < 36 * 3600:
        return f"{round(seconds / 3600)} h ago"
    return f"{round(seconds / 86400)} days ago"


def _table(progress: Progress, now: float) -> str:
    lines = []
    width = max([len(e.label) for ch in progress.chapters for e in ch.exercises] + [24]) + 2
    for ch in progress.chapters:
        if ch.path is None:
            lines.append(f"{ch.file}   MISSING: not handed in")
            continue
        stamp = _dt.datetime.fromtimestamp(ch.saved).strftime("%Y-%m-%d %H:%M")
        head = f"{ch.file}   saved {stamp} ({_ago(now - ch.saved)})"
        if ch.saved_as:
            head += f"   [saved as {ch.saved_as!r}]"
        lines.append(head)
        if ch.problem:
            lines.append(f"  ! {ch.problem}")
        for e in ch.exercises:
            points = f"{e.points:g} pt" + ("" if e.points == 1 else "s")
            note = f"   ({e.note})" if e.note else ""
            lines.append(f"  {e.label:<{width}}{e.state:<11}{points}{note}")
    n = sum(len(ch.exercises) for ch in progress.chapters)
    lines.append(f"{progress.count(PASSED)} passed, {progress.count(NOT_YET)} not yet, "
                 f"{progress.count(NOT_TRIED)} not tried, of {n} exercises in "
                 f"{sum(ch.path is not None for ch in progress.chapters)} of {len(progress.chapters)} chapters.")
    lines.append("The self-checks are for you; your grade comes from the TAs' tests on the files you hand in.")
    return "\n".join(lines)


# --------------------------------------------------------------------------- hand-in

def _in_kernel() -> bool:
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover
        return False
    shell = get_ipython()
    return shell is not None and getattr(shell, "kernel", None) is not None


def _on_binder() -> bool:
    return any(os.environ.get(v) for v in ("BINDER_LAUNCH_HOST", "BINDER_REQUEST", "BINDER_REPO_URL",
                                           "BINDER_SERVICE_HOST"))


def _folder(folder) -> Path:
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


def _name(name) -> str:
    if name is not None:
        if not str(name).strip():
            raise ValueError("handin: name is empty; give your LMS login, e.g. handin(name='jdoe')")
        return str(name)
    guess = _guess_name()
    if not guess:
        raise ValueError("handin needs your name: call l5.handin(name='your LMS login') "
                         "(or python3 run.py handin --name YOUR_LOGIN); it goes into the zip's name")
    return guess


def _write_zip(dest: Path, files: list[Path]) -> None:
    """Write the zip next to the notebooks, atomically: a half-written zip never replaces a good one."""
    fd, tmp = tempfile.mkstemp(dir=dest.parent, prefix=".handin-", suffix=".zip.tmp")
    os.close(fd)
    try:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            for path in files:
                zf.write(path, arcname=path.name)
        os.replace(tmp, dest)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _offer_download(path: Path) -> None:
    from IPython.display import HTML, display

    try:
        href = os.path.relpath(path, Path.cwd())
    except ValueError:
        href = path.name
    href = "/".join(href.split(os.sep))
    display(HTML(f'<p><a class="lecture5-handin-link" href="{html.escape(href)}" '
                 f'download="{html.escape(path.name)}">⬇ Download {html.escape(path.name)}</a> '
                 "and upload it to the course page on the LMS.</p>"))


SAVE_FIRST = ("Save every notebook first (Ctrl+S, or File ▸ Save All): handin reads the files on "
              "disk, and the files on disk are what gets graded.")


def handin(folder=None, name=None, *, chapters=None, timeout: float = 60, progress_bar: bool = True):
    """Check and pack your work: the progress table, then ``lecture5-handin-<name>.zip``.

    Parameters
    ----------
    folder : path, optional
        The folder with your chapter notebooks; default: the folder of the running
        notebook (in a terminal: the current folder).
    name : str, optional
        Your LMS login; it names the zip. Default: your user name, except on Binder
        (where everyone is ``jovyan``), which needs it.
    chapters, timeout, progress_bar
        The chapter files (default: the course's), seconds per cell, the progress bar.

    Returns
    -------
    pathlib.Path
        The zip, in ``folder``. ``None`` when run inside a hand-in's or the grader's own
        kernel, or without ``folder`` in a kernel that no Jupyter server started (nbval,
        nbclient): a chapter's ``l5.handin()`` cell does nothing there. ``None`` also
        when called without ``name`` in a notebook: it then shows a form (the login,
        prefilled where it can be guessed, and a button) and hands in when the button
        is pressed, so that *Run All* never starts a hand-in by itself.
    """
    if os.environ.get(RUNNING) or os.environ.get("NBGRADER_EXECUTION"):
        print("(l5.handin() does nothing while the notebooks are being checked or graded)")
        return None
    if folder is None and _in_kernel() and not os.environ.get("JPY_SESSION_NAME"):
        # a kernel no Jupyter server started (nbval, nbclient, nbconvert): a chapter's own
        # hand-in cell run by a test or a script must not pack the folder it runs in
        print("(l5.handin() hands in only from JupyterLab or Jupyter Notebook; here it does nothing)")
        return None
    folder = _folder(folder)
    if name is None and _in_kernel():
        _form(folder, chapters=chapters, timeout=timeout, progress_bar=progress_bar)
        return None
    return _handin(folder, name, chapters=chapters, timeout=timeout, progress_bar=progress_bar)


def _guess_name() -> str:
    guess = None if _on_binder() else (os.environ.get("JUPYTERHUB_USER") or getpass.getuser())
    return "" if not guess or guess.lower() in _ANONYMOUS else guess


def _form(folder: Path, **options):
    """The notebook's hand-in form: a login field and a button that runs the hand-in below it.

    Displays it and returns the ``VBox``, with ``login``, ``button`` and ``output``."""
    import ipywidgets as widgets
    from IPython.display import display

    login = widgets.Text(value=_guess_name(), placeholder="your LMS login", description="LMS login",
                         style={"description_width": "initial"})
    button = widgets.Button(description="Check and pack my notebooks", icon="archive",
                            layout=widgets.Layout(width="auto"))
    output = widgets.Output()

    def on_click(_):
        output.clear_output()
        with output:
            if not login.value.strip():
                print("Type your LMS login first: it goes into the zip's name.")
                return
            button.disabled = True
            try:
                _handin(folder, login.value.strip(), remind=False, **options)   # the form said it
            except Exception as exc:   # a clear message in the form, never a lost click
                print(f"hand-in failed: {exc}")
            finally:
                button.disabled = False

    button.on_click(on_click)
    button.add_class("lecture5-handin-button")
    login.add_class("lecture5-handin-login")
    box = widgets.VBox([widgets.HBox([login, button]), output])
    box.login, box.button, box.output = login, button, output
    print(SAVE_FIRST)
    display(box)
    return box


def _handin(folder: Path, name, *, chapters=None, timeout: float = 60, progress_bar: bool = True,
            remind: bool = True) -> Path:
    dest = folder / zip_name(_name(name))
    if remind:
        print(SAVE_FIRST, flush=True)
    progress = check_progress(folder, chapters=chapters, timeout=timeout, progress_bar=progress_bar)
    for w in progress.warnings:
        print(f"warning: {w}")
    print(progress.table())
    files = [ch.path for ch in progress.chapters if ch.path is not None]
    if not files:
        raise FileNotFoundError(f"handin: no chapter notebook in {folder}; nothing to hand in "
                                f"(expected {', '.join(ch.file for ch in progress.chapters[:3])} …)")
    _write_zip(dest, files)
    print(f"wrote {dest} ({len(files)} of {len(progress.chapters)} chapter notebooks)")
    if _in_kernel():
        _offer_download(dest)
    elif _on_binder():
        print("On Binder: right-click the zip in the file browser ▸ Download, then upload it to the LMS.")
    else:
        print("Upload this zip to the course page on the LMS.")
    return dest


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python3 run.py handin",
                                description="Run your notebooks' self-checks, show your progress, "
                                            "and pack them into lecture5-handin-<name>.zip.")
    p.add_argument("folder", nargs="?", type=Path, help="the folder of your chapter notebooks "
                   "(default: notebooks/ of the course)")
    p.add_argument("--name", help="your LMS login (it names the zip; default: your user name)")
    p.add_argument("--timeout", type=float, default=60, help="seconds per cell (default 60)")
    args = p.parse_args(argv)
    folder = args.folder
    if folder is None:
        from .course import NOTEBOOKS

        folder = NOTEBOOKS
    try:
        handin(folder, args.name, timeout=args.timeout)
    except (ValueError, FileNotFoundError) as exc:
        print(exc, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The hand-in itself: check the saved chapters, print the table, write one zip to upload.

``l5.handin()`` (in a notebook) and ``python3 run.py handin`` (:mod:`lecture5.student.cli`,
in a terminal) do the same:

1. find the chapter notebooks in the folder, as they are *saved on disk*
   (:mod:`lecture5.student.find`: a missing chapter, and one saved under another name, are
   warned about);
2. run each from the top in a fresh kernel and read what its visible self-checks said
   (:mod:`lecture5.student.run`);
3. print the progress table (:mod:`lecture5.student.table`);
4. write ``lecture5-handin-<name>.zip`` next to the notebooks (:func:`write_zip`), holding the
   files under their original names; in a notebook, offer it as a download link.
"""

from __future__ import annotations

import os
import tempfile
import zipfile
from pathlib import Path

from .. import personal
from . import form
from .find import notebook_folder
from .names import zip_name
from .run import RUNNING, check_progress

__all__ = ["SAVE_FIRST", "write_zip", "handin", "pack"]

SAVE_FIRST = ("Save every notebook first (Ctrl+S, or File ▸ Save All): handin reads the files on "
              "disk, and the files on disk are what gets graded.")


def write_zip(dest: Path, files: list[Path], texts: dict[str, str] | None = None) -> None:
    """Write ``files`` (by their base names), and ``texts`` (``{name: text}``), into the zip ``dest``,
    atomically: a half-written zip never replaces a good one, and no temporary file is left behind."""
    fd, tmp = tempfile.mkstemp(dir=dest.parent, prefix=".handin-", suffix=".zip.tmp")
    os.close(fd)
    try:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            for path in files:
                zf.write(path, arcname=path.name)
            for name, text in (texts or {}).items():
                zf.writestr(name, text)
        os.replace(tmp, dest)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _login(name, folder=None) -> str:
    """The login that names the zip: ``name``, else the login of the personal numbers
    (:func:`lecture5.personal.student`), else :func:`lecture5.student.form.guess_name`'s."""
    if name is not None:
        if not str(name).strip():
            raise ValueError("handin: name is empty; give your LMS login, e.g. handin(name='jdoe')")
        return str(name)
    guess = personal.student(folder=folder) or form.guess_name()
    if not guess:
        raise ValueError("handin needs your name: call l5.handin(name='your LMS login') "
                         "(or python3 run.py handin --name YOUR_LOGIN); it goes into the zip's name")
    return guess


def pack(folder: Path, name, *, chapters=None, timeout: float = 60, progress_bar: bool = True,
         remind: bool = True) -> Path:
    """Check ``folder``'s chapters, print the warnings and the table, write the zip; its path."""
    login = _login(name, folder)
    dest = Path(folder) / zip_name(login)
    if remind:
        print(SAVE_FIRST, flush=True)
    worked = personal.student(folder=folder)
    if worked and personal.key(worked) != personal.key(login):
        print(f"warning: your personal numbers were worked out as {personal.key(worked)}, but you hand in as "
              f"{personal.key(login)}. The grader computes the numbers of {personal.key(login)}, so the "
              "personal items will not match: hand in under the login you worked as (or set that login "
              "with l5.login and rerun the chapters).")
    progress = check_progress(folder, chapters=chapters, timeout=timeout, progress_bar=progress_bar,
                              student=login)
    for w in progress.warnings:
        print(f"warning: {w}")
    print(progress.table())
    files = [ch.path for ch in progress.chapters if ch.path is not None]
    if not files:
        raise FileNotFoundError(f"handin: no chapter notebook in {folder}; nothing to hand in "
                                f"(expected {', '.join(ch.file for ch in progress.chapters[:3])} …)")
    # the login the notebooks were worked under travels with them: the grader compares it with the submitter
    write_zip(dest, files, {personal.LOGIN_FILE: f"{worked or login}\n"})
    print(f"wrote {dest} ({len(files)} of {len(progress.chapters)} chapter notebooks)")
    if form.in_kernel():
        form.offer_download(dest)
    elif form.on_binder():
        print("On Binder: right-click the zip in the file browser ▸ Download, then upload it to the LMS.")
    else:
        print("Upload this zip to the course page on the LMS.")
    return dest


def handin(folder=None, name=None, *, chapters=None, timeout: float = 60, progress_bar: bool = True):
    """Check and pack your work: the progress table, then ``lecture5-handin-<name>.zip``.

    Parameters
    ----------
    folder : path, optional
        The folder with your chapter notebooks; default: the folder of the running
        notebook (in a terminal: the current folder).
    name : str, optional
        Your LMS login; it names the zip. Default: your login (``l5.student()``, the one that
        set your personal numbers), else your user name, except on Binder (where everyone
        is ``jovyan``), which needs it.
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
    if folder is None and form.in_kernel() and not os.environ.get("JPY_SESSION_NAME"):
        # a kernel no Jupyter server started (nbval, nbclient, nbconvert): a chapter's own
        # hand-in cell run by a test or a script must not pack the folder it runs in
        print("(l5.handin() hands in only from JupyterLab or Jupyter Notebook; here it does nothing)")
        return None
    folder = notebook_folder(folder)
    options = {"chapters": chapters, "timeout": timeout, "progress_bar": progress_bar}
    if name is None and form.in_kernel():
        # the form says SAVE_FIRST once, above itself, so the hand-in it starts does not repeat it
        form.show_form(lambda login: pack(folder, login, remind=False, **options),
                       login=personal.student(folder=folder) or form.guess_name(), intro=SAVE_FIRST)
        return None
    return pack(folder, name, **options)

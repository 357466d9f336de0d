"""One login for the personal numbers and the hand-in: ``l5.login()`` and ``l5.student()``.

* ``l5.student()`` is the login that sets the student's personal numbers
  (:func:`lecture5.personal.student`: ``LECTURE5_STUDENT``, else ``JUPYTERHUB_USER``, else the
  file :data:`~lecture5.personal.LOGIN_FILE` in the notebook folder), ``""`` when none is set.
* ``l5.login()`` (chapter 0's first cells) says which login is in use and where it came from;
  with none, it shows a small form (a login field and a button, :func:`lecture5.student.form.show_login`)
  that writes the file once for every chapter of the folder. ``l5.login("jdoe")`` does the same
  without widgets, for a Jupyter where they do not render.

The hand-in names its zip by the same login (:func:`lecture5.student.pack.handin`) and carries it.
"""

from __future__ import annotations

import os
from pathlib import Path

from .. import personal
from . import form
from .find import notebook_folder
from .run import RUNNING

__all__ = ["login", "student", "describe"]

_WHERE = {personal.STUDENT_VAR: "the variable LECTURE5_STUDENT",
          personal.HUB_VAR: "your JupyterHub account",
          personal.LOGIN_FILE: f"{personal.LOGIN_FILE} in this folder"}


def student() -> str:
    """The login that sets your personal numbers, ``""`` if none is set (see the module's docstring)."""
    return personal.student(folder=_folder())


def _folder() -> Path:
    try:
        return notebook_folder()
    except ValueError:  # pragma: no cover - notebook_folder() without a folder never raises
        return Path.cwd()


def describe(login: str, where: str) -> str:
    """What the login cell prints for a login found in ``where``."""
    return (f"Your login: {login} (from {_WHERE.get(where, where)}). Your personal numbers come from it, "
            "and your hand-in is named by it: it must be the login your course grades you under.")


def _grading() -> bool:
    return bool(os.environ.get("NBGRADER_EXECUTION") or os.environ.get(RUNNING))


def login(name: str | None = None, *, folder=None):
    """Show your login (``l5.login()``), or set it (``l5.login("jdoe")``); the login, or None.

    With ``name`` the login is written to :data:`~lecture5.personal.LOGIN_FILE` in ``folder``
    (default: the notebook's folder), where every chapter of that folder reads it. Without one,
    the login in use is printed; if there is none, a form asks for it (in a notebook), else
    the message says how to set one. While a notebook is being graded or checked for the
    hand-in nothing is written: the grader sets the login itself.
    """
    folder = notebook_folder(folder)
    if name is not None:
        name = str(name).strip()
        if not personal.key(name):
            print("That login is empty: give your LMS login, e.g. l5.login(\"jdoe\").")
            return None
        if _grading():
            print(f"(l5.login({name!r}) writes nothing while the notebook is graded or checked)")
            return personal.student(folder=folder) or None
        path = personal.remember(name, folder)
        print(f"Logged in as {personal.key(name)}: saved in {path.name}, next to your notebooks; "
              "every chapter in this folder uses it, and your hand-in carries it.")
        login_, where = personal.source(folder=folder)
        if where != personal.LOGIN_FILE:
            print(f"Note: {_WHERE[where]} says {login_!r}, and it wins over the file: your numbers "
                  f"come from {personal.key(login_)}.")
        return login_
    login_, where = personal.source(folder=folder)
    if login_:
        print(describe(personal.key(login_), where))
        return login_
    if _grading() or not form.in_kernel():
        print(personal.HOW_TO_LOGIN)
        return None
    form.show_login(lambda typed: login(typed, folder=folder), login=form.guess_name())
    return None

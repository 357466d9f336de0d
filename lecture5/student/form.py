"""Where the hand-in runs, and its face in a notebook: the login form and the download link.

* :func:`in_kernel`, :func:`on_binder`: a Jupyter kernel, and Binder (where everyone is
  ``jovyan`` and a session is deleted when it stops);
* :func:`guess_name`: the student's login where the machine knows it;
* :func:`show_form`: the ipywidgets form (a login field and a button), so that *Run All*
  never starts a hand-in by itself;
* :func:`show_login`: the same form for chapter 0's login cell (``l5.login()``);
* :func:`offer_download`: the zip as a download link.

ipywidgets and IPython are imported on first use.
"""

from __future__ import annotations

import getpass
import html
import os
from pathlib import Path
from typing import Callable

__all__ = ["BINDER_VARIABLES", "in_kernel", "on_binder", "guess_name", "show_form", "show_login", "offer_download"]

#: Environment variables that Binder sets in its sessions.
BINDER_VARIABLES = ("BINDER_LAUNCH_HOST", "BINDER_REQUEST", "BINDER_REPO_URL", "BINDER_SERVICE_HOST")

#: User names that say nothing about who the student is (Binder's, a container's).
_ANONYMOUS = {"jovyan", "root", "user", "student", "runner", "nobody", "ubuntu", "admin"}


def in_kernel() -> bool:
    """Whether this runs in a Jupyter kernel (not a terminal, not a plain IPython)."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover
        return False
    shell = get_ipython()
    return shell is not None and getattr(shell, "kernel", None) is not None


def on_binder(environ=None) -> bool:
    """Whether this runs on Binder (any of :data:`BINDER_VARIABLES` set).

    >>> on_binder({"BINDER_LAUNCH_HOST": "https://mybinder.org/"}), on_binder({"HOME": "/home/jo"})
    (True, False)
    """
    environ = os.environ if environ is None else environ
    return any(environ.get(v) for v in BINDER_VARIABLES)


def guess_name(environ=None, user: str | None = None) -> str:
    """The student's login where the machine knows it (JupyterHub's user, else the account),
    ``""`` on Binder or for an account that names nobody (``jovyan``, ``root`` …).

    >>> guess_name({"JUPYTERHUB_USER": "jdoe"}), guess_name({}, user="jovyan")
    ('jdoe', '')
    >>> guess_name({"JUPYTERHUB_USER": "jdoe", "BINDER_REQUEST": "v2/gh/x/y"})
    ''
    """
    environ = os.environ if environ is None else environ
    if on_binder(environ):
        return ""
    guess = environ.get("JUPYTERHUB_USER") or user or getpass.getuser()
    return "" if not guess or guess.lower() in _ANONYMOUS else guess


def show_form(submit: Callable[[str], object], *, login: str = "", intro: str = ""):
    """Display the hand-in form: a login field (prefilled with ``login``) and a button that
    calls ``submit(login)`` with the typed login, its printout below the button.

    Returns the ``VBox``, with ``login``, ``button`` and ``output`` as attributes. An empty
    login gets a message instead; an error of ``submit`` is printed in the form, never lost.
    """
    import ipywidgets as widgets
    from IPython.display import display

    field = widgets.Text(value=login, placeholder="your LMS login", description="LMS login",
                         style={"description_width": "initial"})
    button = widgets.Button(description="Check and pack my notebooks", icon="archive",
                            layout=widgets.Layout(width="auto"))
    output = widgets.Output()

    def on_click(_):
        output.clear_output()
        with output:
            if not field.value.strip():
                print("Type your LMS login first: it goes into the zip's name.")
                return
            button.disabled = True
            try:
                submit(field.value.strip())
            except Exception as exc:  # noqa: BLE001 - a clear message in the form, never a lost click
                print(f"hand-in failed: {exc}")
            finally:
                button.disabled = False

    button.on_click(on_click)
    button.add_class("lecture5-handin-button")
    field.add_class("lecture5-handin-login")
    box = widgets.VBox([widgets.HBox([field, button]), output])
    box.login, box.button, box.output = field, button, output
    if intro:
        print(intro)
    display(box)
    return box


def show_login(submit: Callable[[str], object], *, login: str = ""):
    """Display chapter 0's login form: a login field (prefilled with ``login``) and a **Log in**
    button that calls ``submit(login)``, its printout below; and, for a Jupyter that shows no
    widgets, the line of code that does the same. Returns the ``VBox`` (``login``, ``button``,
    ``output`` as attributes)."""
    import ipywidgets as widgets
    from IPython.display import display

    print("No login is set yet. Type your LMS login (the one your course grades you under) and press "
          "Log in; it sets your personal numbers in every chapter and names your hand-in.\n"
          "No form below? Run  l5.login(\"your LMS login\")  in a cell instead.")
    field = widgets.Text(value=login, placeholder="your LMS login", description="LMS login",
                         style={"description_width": "initial"})
    button = widgets.Button(description="Log in", icon="user", layout=widgets.Layout(width="auto"))
    output = widgets.Output()

    def on_click(_):
        output.clear_output()
        with output:
            if not field.value.strip():
                print("Type your LMS login first.")
                return
            try:
                submit(field.value.strip())
            except Exception as exc:  # noqa: BLE001 - a clear message in the form, never a lost click
                print(f"login failed: {exc}")

    button.on_click(on_click)
    button.add_class("lecture5-login-button")
    field.add_class("lecture5-login-field")
    box = widgets.VBox([widgets.HBox([field, button]), output])
    box.login, box.button, box.output = field, button, output
    display(box)
    return box


def offer_download(path: Path) -> None:
    """Display a download link to ``path`` (relative to the kernel's folder, as JupyterLab serves it)."""
    from IPython.display import HTML, display

    try:
        href = os.path.relpath(path, Path.cwd())
    except ValueError:
        href = path.name
    href = "/".join(href.split(os.sep))
    display(HTML(f'<p><a class="lecture5-handin-link" href="{html.escape(href)}" '
                 f'download="{html.escape(path.name)}">⬇ Download {html.escape(path.name)}</a> '
                 "and upload it to the course page on the LMS.</p>"))

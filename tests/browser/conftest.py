"""Session fixtures of the real-browser tests: the Binder env, one JupyterLab server, one chromium.

Every test here is marked ``browser`` and runs on one xdist worker (tests/conftest.py), so the
session has one server and one browser.

The server runs from the Binder environment built from ``binder/`` alone (see
``scripts/build_binder_env.py``), through ``binder/start`` as on Binder. It
serves a throwaway copy of the masters (``masters/``) and of the student
notebooks (``notebooks/``), so a run never dirties the repository. Screenshots
go to ``artifacts/browser/``.

Chromium is Debian's (``/usr/bin/chromium``). When it is missing the tests
fail and say how to install it; only outside CI (``CI`` unset) do they skip.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from scripts import build_binder_env, lab_harness

ROOT = Path(__file__).resolve().parents[2]

MASTERS = ROOT / "autograder" / "source" / "lecture5"
STUDENT = ROOT / "notebooks"
ARTIFACTS = ROOT / "artifacts" / "browser"


def _unavailable(reason: str):
    if os.environ.get("CI"):
        pytest.fail(reason, pytrace=False)
    pytest.skip(reason + " (skipped only because CI is unset; in CI this fails)")


@pytest.fixture(scope="session")
def chromium():
    if not (Path(lab_harness.CHROMIUM).exists() and os.access(lab_harness.CHROMIUM, os.X_OK)):
        _unavailable(lab_harness.chromium_missing_message())
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        _unavailable("the Python package playwright is missing: install the project venv from constraints.txt")
    return lab_harness.CHROMIUM


@pytest.fixture(scope="session")
def binder_env():
    """Folder with ``venv/`` (the built Binder env) and ``repo/`` (the copy it was installed from)."""
    return build_binder_env.ensure_env(verbose=True)


@pytest.fixture(scope="session")
def lab_root(tmp_path_factory):
    root = tmp_path_factory.mktemp("lab-root")
    if MASTERS.is_dir():
        shutil.copytree(MASTERS, root / "masters", ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    if STUDENT.is_dir():
        shutil.copytree(STUDENT, root / "notebooks", ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    return root


@pytest.fixture(scope="session")
def lab_server(chromium, binder_env, lab_root, tmp_path_factory):
    start = binder_env / "repo" / "binder" / "start"
    server = lab_harness.LabServer(binder_env / "venv", lab_root, tmp_path_factory.mktemp("lab-work"),
                                   start_script=start if start.exists() else None)
    server.start()
    yield server
    server.stop()


@pytest.fixture(scope="session")
def browser(lab_server, tmp_path_factory):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        context = lab_harness.launch_chromium(p, tmp_path_factory.mktemp("chromium") / "profile")
        yield context
        context.close()


@pytest.fixture(scope="session")
def artifacts():
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS


@pytest.fixture(scope="session")
def lab(browser, lab_server):
    """The one JupyterLab tab of the session (loaded once; notebooks are opened in it)."""
    page = lab_harness.LabPage(browser, lab_server).load()
    yield page
    page.close()


@pytest.fixture
def open_notebook(lab, lab_server):
    """``open_notebook("masters/00_hallway.ipynb")`` → a :class:`lab_harness.NotebookPage`, opened from the File menu.

    Afterwards the notebook is closed and its kernel shut down, so one notebook
    at a time uses the two cores.
    """
    opened = []

    def _open(path: str):
        nb = lab.open_notebook(path)
        opened.append(nb)
        return nb

    yield _open
    for nb in opened:
        nb.close()
    lab_server.shutdown_kernels()

"""Shared test set-up, and the suite's tiers.

* The venv's bin/ on PATH (nbgrader runs alembic), headless matplotlib.
* The markers of the heavy tests, registered here and only here (:data:`TIERS`), and which
  tests carry them (:data:`HEAVY`): ``--quick`` leaves every one of them out, for iterating.
  ``python3 run.py test`` runs them all.
* Under pytest-xdist (``run.py test`` passes ``-n <workers> --dist loadgroup``, one worker per core and half as many again), each heavy module is
  one group (:data:`SHARED`, :func:`group_of`) run by one worker, so its module fixture (an
  nbgrader batch, a sandboxed ``lecture5-grade`` run, the executed notebooks, the JupyterLab
  server) is built once; the longest groups start first (:data:`FIRST`); the rest is spread
  test by test.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import pytest

os.environ["PATH"] = str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", "")
os.environ.setdefault("MPLBACKEND", "Agg")
# The login of the personal numbers (lecture5.personal) for every notebook, kernel and check the suite
# runs: the masters compute their personal answers from it, and nbval of the release sees its numbers.
os.environ.setdefault("LECTURE5_STUDENT", "test-student")

ROOT = Path(__file__).resolve().parents[1]

#: marker → what it marks; ``--quick`` deselects all of them.
TIERS = {
    "browser": "drives JupyterLab in a real headless chromium",
    "binder": "builds (or reuses) the Binder environment from binder/ alone",
    "sandbox": "grades batches with lecture5-grade in the bubblewrap sandbox, or starts real sandboxed kernels",
    "nbgrader": "runs nbgrader autograde batches on every real chapter",
}

#: (marker, file or folder, what in it: None for every test, else test names or fixture names)
HEAVY = [
    ("browser", "tests/browser", None),
    ("binder", "tests/notebooks/test_binder_env.py", {"env"}),
    ("sandbox", "tests/grading/test_cli.py", {"graded", "postgres"}),
    ("sandbox", "tests/grading/test_tamper.py", None),
    ("sandbox", "tests/grading/test_sandbox.py", {"host", "test_one_worker_gives_each_kernel_its_own_runtime_folder"}),
    ("sandbox", "tests/grading/test_handin_roundtrip.py", None),
    ("sandbox", "tests/grading/test_personal_grading.py", None),
    ("sandbox", "tests/grading/test_environment.py", {"test_grades_with_a_venv_under_tmp"}),
    ("sandbox", "tests/grading/test_similarity.py", {"test_lecture5_grade_writes_the_report_and_names_the_copied_pair"}),
    ("nbgrader", "tests/grading/test_properties.py", {"graded", "test_combined_wrong_answers_grade_as_each_alone"}),
]

#: Files whose tests share expensive module or session state: each file stays on one xdist worker.
#: Notebooks executed once per session (tests/notebooks/released.py) are shared by two files, so
#: those two are one group.
SHARED = {
    "tests/browser": "browser",
    "tests/notebooks/test_binder_env.py": "binder-env",   # built once, under a file lock, for both groups
    "tests/grading/test_cli.py": "grade-cli",
    "tests/grading/test_tamper.py": "grade-tamper",
    "tests/grading/test_sandbox.py": "grade-sandbox",
    "tests/grading/test_handin_roundtrip.py": "handin-roundtrip",
    "tests/grading/test_personal_grading.py": "personal-grading",
    "tests/grading/test_properties.py": "properties",
    "tests/notebooks/test_notebooks.py": "released-notebooks",
    "tests/notebooks/test_no_early_answers.py": "released-notebooks",
    "tests/notebooks/test_publish.py": "publish",
}


#: Groups split by a parameter: one group per chapter (``properties-05_bellman``), so the workers
#: share the chapters' batches out. The two files that read the released notebooks' one execution
#: split the same way, so a chapter's tests in both run where it was executed.
SPLIT = {"tests/grading/test_properties.py": "path", "tests/notebooks/test_notebooks.py": "path",
         "tests/notebooks/test_no_early_answers.py": "path"}

#: The longest groups start first, so that none is left to run alone at the end; and the ones that
#: mostly wait (the browser, the sandboxed batches: about half their time is kernels starting, cells
#: running out their timeouts, pages loading) alternate with the ones that compute (the property
#: batches of the longest chapters), so that the workers' waits leave no core idle. Before, the five
#: waiting groups started together and the two cores were 71% busy over the run (measured).
FIRST = ("browser", "properties-09_dagger_preview", "personal-grading", "properties-06_behavior_cloning", "grade-cli",
         "properties-08_cliff_cost", "grade-tamper", "properties-02_policy_trajectory", "handin-roundtrip",
         "properties", "released-notebooks", "grade-sandbox", "publish", "binder-env")


def pytest_addoption(parser):
    parser.addoption("--quick", action="store_true",
                     help=f"leave out the heavy tiers ({', '.join(TIERS)}): for iterating; CI runs everything")


def pytest_configure(config):
    for name, text in TIERS.items():
        config.addinivalue_line("markers", f"{name}: {text} (left out by --quick)")


def _under(item, place: str) -> bool:
    """``item`` is in the file or folder ``place`` (relative to the repository). Paths are compared
    as text: resolving each of 2,500 items' paths for each of ten places took 3 s of every collection."""
    path = Path(item.path)
    try:
        rel = path.relative_to(ROOT).as_posix()
    except ValueError:   # reached through a symlink
        rel = path.resolve().relative_to(ROOT).as_posix()
    place = place.rstrip("/")
    return rel == place or rel.startswith(place + "/")


def group_of(nodeid: str) -> str | None:
    """The worker group of a test, from its node id alone (the xdist controller has only those).

    nbval's cells of one notebook share its kernel, so a notebook is one group, in order; a
    file of :data:`SHARED` is one group (split by chapter for :data:`SPLIT`); else None.
    """
    path = nodeid.split("::", 1)[0]
    if path.endswith(".ipynb"):
        return "nbval-" + path
    for place, name in SHARED.items():
        if path == place or path.startswith(place.rstrip("/") + "/"):
            if path in SPLIT and nodeid.endswith("]"):
                stems = [s for s in nodeid[nodeid.index("[") + 1:-1].split("-") if re.match(r"^\d\d_\w+$", s)]
                if stems:
                    return f"{name}-{stems[0]}"
            return name
    return None


def _rank(item) -> int:
    group = group_of(item.nodeid) or ""
    return next((i for i, name in enumerate(FIRST) if group == name or group.startswith(name + "-")), len(FIRST))


@pytest.hookimpl(tryfirst=True, optionalhook=True)
def pytest_xdist_make_scheduler(config, log):
    """``--dist loadgroup`` with the groups of :func:`group_of`. (xdist 3.8's own loadgroup renames
    node ids, which pytest 9.2 no longer allows: its groups silently fall apart.)"""
    if config.getoption("dist") != "loadgroup":
        return None
    from xdist.scheduler import LoadScopeScheduling

    class GroupScheduling(LoadScopeScheduling):
        def _split_scope(self, nodeid: str) -> str:
            return group_of(nodeid) or nodeid

    return GroupScheduling(config, log)


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    for item in items:
        for marker, place, which in HEAVY:
            if _under(item, place) and (which is None or which & ({item.originalname if hasattr(item, "originalname")
                                                                   else item.name} | set(getattr(item, "fixturenames", ())))):
                item.add_marker(getattr(pytest.mark, marker))
    items.sort(key=_rank)   # stable: the order within a group, and of everything else, is kept
    if config.getoption("--quick"):
        keep, drop = [], []
        for item in items:
            (drop if any(item.get_closest_marker(m) for m in TIERS) else keep).append(item)
        if drop:
            config.hook.pytest_deselected(items=drop)
            items[:] = keep

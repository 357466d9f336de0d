"""The course's nbgrader pipeline, defined once.

Both ways of grading use it: ``nbgrader`` run on ``autograder/`` (the course config,
``autograder/nbgrader_config.py``, calls :func:`configure`; the grading-property tests
go this way through ``autograde`` of ``tests/course_grading.py``) and ``lecture5-grade`` (its
workers load that same course config and only point it at their own folder with
:func:`point_at`). So a student is graded by the same preprocessors either way.

Only strings are set here: nothing of nbgrader is imported until nbgrader itself
builds the preprocessors.

Examples
--------
>>> from traitlets.config import Config
>>> c = Config()
>>> configure(c, "/srv/course")
>>> c.Autograde.autograde_preprocessors[0]
'lecture5.grading.execute.GradingExecute'
>>> c.ScrubHiddenTests.source_dir
'/srv/course/source/lecture5'
>>> check(c) is None
True
"""

from __future__ import annotations

import os
from pathlib import Path

from ..notebook import ASSIGNMENT
from .sandbox import KERNEL_NAME
from .settings import GradingSettings

__all__ = ["AUTOGRADE", "FEEDBACK", "configure", "point_at", "check", "PipelineError", "nbgrader_config"]

#: ``nbgrader autograde``: run with the grader's Execute (completion marker, transformer
#: reset, event log, output cap, time budget), then nbgrader's own steps.
AUTOGRADE = [
    "lecture5.grading.execute.GradingExecute",
    "nbgrader.preprocessors.IgnorePattern",
    "nbconvert.preprocessors.ClearMetadataPreprocessor",
    "nbgrader.preprocessors.LimitOutput",
    "nbgrader.preprocessors.SaveAutoGrades",
    "nbgrader.preprocessors.AssignLatePenalties",
    "nbgrader.preprocessors.CheckCellMetadata",
]

#: ``nbgrader generate_feedback``: never show hidden-test source, nor output lines quoting it.
FEEDBACK = [
    "nbgrader.preprocessors.GetGrades",
    "nbgrader.preprocessors.ClearHiddenTests",
    "lecture5.grading.execute.ScrubHiddenTests",
    "nbconvert.preprocessors.CSSHTMLHeaderPreprocessor",
]


class PipelineError(ValueError):
    """A course config that does not set up this pipeline."""


def configure(c, root) -> None:
    """Set up the whole grading pipeline on the traitlets config ``c`` of the course at ``root``."""
    # What a student sees where a solution was.
    c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\nraise NotImplementedError()"}
    c.ClearSolutions.text_stub = "YOUR ANSWER HERE"
    c.Autograde.autograde_preprocessors = list(AUTOGRADE)
    c.GenerateFeedback.preprocessors = list(FEEDBACK)
    # A per-cell timeout whose interrupt reaches the kernel; the rest of the notebook still runs.
    c.Execute.timeout = 30
    c.Execute.interrupt_on_timeout = True
    # A kernel that is slow to start on a loaded machine is not the student's fault (nbclient's
    # default of 60 s failed a whole notebook once under a parallel test run).
    c.Execute.startup_timeout = 180
    # Restore deleted test cells from the gradebook, not only edited ones.
    c.OverwriteCells.add_missing_cells = True
    point_at(c, root)


def point_at(c, root) -> None:
    """The parts of the pipeline that name folders of the course at ``root``: the masters, the release."""
    root = Path(root)
    c.ScrubHiddenTests.source_dir = str(root / "source" / ASSIGNMENT)
    c.ScrubHiddenTests.release_dir = str(root / "release" / ASSIGNMENT)
    c.GradingExecute.master_dir = str(root / "source" / ASSIGNMENT)


def check(c, where: str = "the course config") -> None:
    """Raise :class:`PipelineError` unless ``c`` runs this pipeline.

    The grader's promises rest on these settings (the completion marker, named events,
    scrubbed feedback, interrupted endless loops, restored test cells); a course config
    may change others, such as the timeout, after :func:`configure`.
    """
    wanted = {("Autograde", "autograde_preprocessors"): AUTOGRADE,
              ("GenerateFeedback", "preprocessors"): FEEDBACK,
              ("Execute", "interrupt_on_timeout"): True,
              ("OverwriteCells", "add_missing_cells"): True}
    wrong = [f"{section}.{key}" for (section, key), want in wanted.items()
             if (c[section].get(key) if section in c else None) != want]
    if wrong:
        raise PipelineError(f"{where} does not set up the grading pipeline ({', '.join(wrong)} "
                            "differ): it must call lecture5.grading.pipeline.configure(c, HERE)")


def nbgrader_config(course_config: Path, root: Path, db_url: str, settings: GradingSettings):
    """The course's nbgrader_config.py, pointed at ``root``, ``db_url`` and the sandbox.

    The course config sets up the pipeline (:func:`configure`); this only adds what is a
    grader process's own: its folder, its gradebook, and the ``settings`` of the run
    (timeout, time budget, output cap, sandbox kernel). Without a course config the
    pipeline is set up here; a course config that sets up another pipeline raises
    :class:`PipelineError`. The course build and every worker use it.
    """
    from traitlets.config import Config, PyFileConfigLoader  # traitlets comes with the course extra

    course_config = Path(course_config)
    if course_config.exists():
        c = PyFileConfigLoader(course_config.name, path=str(course_config.parent)).load_config()
    else:
        c = Config()
        configure(c, root)
    check(c, str(course_config))
    point_at(c, root)
    c.CourseDirectory.root = str(root)
    c.CourseDirectory.course_id = ASSIGNMENT if "course_id" not in c.CourseDirectory \
        else c.CourseDirectory.course_id
    c.CourseDirectory.db_url = db_url
    c.CourseDirectory.assignment_id = ASSIGNMENT
    c.Autograde.create_student = True
    if settings.timeout:
        c.Execute.timeout = int(settings.timeout)
    c.GradingExecute.notebook_budget = int(settings.notebook_budget)
    c.GradingExecute.max_output_bytes = int(settings.max_output_bytes)
    if settings.sandbox or os.name == "posix":
        # ipc sockets in a folder of the kernel's own (Grader._autograde_one), never TCP ports: those
        # cannot cross the sandbox's --unshare-net, and without it (--no-sandbox) the workers' kernels,
        # started side by side, could pick the same port (a TCP port is chosen before the kernel
        # binds it) and die before their first cell
        c.KernelManager.transport = "ipc"
    if settings.sandbox:
        c.Execute.kernel_name = KERNEL_NAME
        # KernelManager.ip and .connection_file: per kernel, in Grader._autograde_one
    return c

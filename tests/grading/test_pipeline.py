"""One grading pipeline: nbgrader on autograder/ and lecture5-grade build the same preprocessors.

The student record (lecture5.grading.results) is tested in test_results.py.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from traitlets.config import PyFileConfigLoader

from lecture5.course import COURSE
from lecture5.grading import pipeline
from lecture5.grading.pipeline import nbgrader_config
from lecture5.grading.settings import GradingSettings

CONFIG = COURSE / "nbgrader_config.py"


def _course_config():
    """autograder/nbgrader_config.py as `nbgrader autograde` (tests/course_grading.py autograde) loads it."""
    return PyFileConfigLoader(CONFIG.name, path=str(CONFIG.parent)).load_config()


def _grader_config(root: Path, **settings):
    return nbgrader_config(CONFIG, root, "sqlite:///" + str(root / "gradebook.db"),
                           GradingSettings(**{"sandbox": True, "notebook_budget": 120, "max_output_bytes": 1000,
                                              **settings}))


def _preprocessors(c, step: str) -> list[type]:
    """The classes nbgrader itself builds from the config for ``step``."""
    from nbgrader.converters import Autograde, GenerateFeedback
    from nbgrader.coursedir import CourseDirectory

    cls = {"autograde": Autograde, "feedback": GenerateFeedback}[step]
    app = cls(coursedir=CourseDirectory(config=c), config=c)
    app.exporter = app.exporter_class(parent=app, config=app.config)  # as BaseConverter.start does
    for pp in app.autograde_preprocessors if step == "autograde" else app.preprocessors:
        app.exporter.register_preprocessor(pp)
    return [type(p) for p in app.exporter._preprocessors]


def test_course_and_grader_run_the_same_pipeline(tmp_path):
    course, grader = _course_config(), _grader_config(tmp_path / "w0")
    for c in (course, grader):
        assert c.Autograde.autograde_preprocessors == pipeline.AUTOGRADE
        assert c.GenerateFeedback.preprocessors == pipeline.FEEDBACK
        assert c.Execute.interrupt_on_timeout is True and c.OverwriteCells.add_missing_cells is True
        assert c.ClearSolutions.code_stub == {"python": "# YOUR CODE HERE\nraise NotImplementedError()"}
    for step, names in (("autograde", pipeline.AUTOGRADE), ("feedback", pipeline.FEEDBACK)):
        built = _preprocessors(course, step)
        # after whatever the exporter itself brings, the pipeline's steps in its order
        assert [t.__name__ for t in built[-len(names):]] == [name.rsplit(".", 1)[1] for name in names]
        assert built == _preprocessors(grader, step)
    from lecture5.grading.execute import GradingExecute, ScrubHiddenTests

    assert _preprocessors(course, "autograde")[0] is GradingExecute
    assert ScrubHiddenTests in _preprocessors(course, "feedback")


def test_each_points_the_pipeline_at_its_own_folder(tmp_path):
    course, root = _course_config(), tmp_path / "w0"
    grader = _grader_config(root, timeout=7)
    assert course.CourseDirectory.root == str(COURSE)
    assert course.ScrubHiddenTests.source_dir == course.GradingExecute.master_dir == str(COURSE / "source" / "lecture5")
    assert course.ScrubHiddenTests.release_dir == str(COURSE / "release" / "lecture5")
    assert course.Execute.timeout == 30
    assert grader.CourseDirectory.root == str(root)
    assert grader.CourseDirectory.course_id == "lecture5"
    assert grader.ScrubHiddenTests.source_dir == grader.GradingExecute.master_dir == str(root / "source" / "lecture5")
    assert grader.ScrubHiddenTests.release_dir == str(root / "release" / "lecture5")
    assert grader.Execute.timeout == 7 and _grader_config(root).Execute.timeout == 30
    assert grader.GradingExecute.notebook_budget == 120 and grader.GradingExecute.max_output_bytes == 1000
    assert grader.Execute.kernel_name == "lecture5-sandbox"


@pytest.mark.parametrize("sandbox", [True, False])
def test_the_graders_kernels_talk_over_ipc_sockets_sandboxed_or_not(tmp_path, sandbox):
    """TCP cannot cross the sandbox's --unshare-net; without the sandbox, TCP ports picked side by side
    by the workers' kernels could be the same one (Grader._autograde_one gives each kernel its folder)."""
    if os.name != "posix" and not sandbox:
        pytest.skip("no ipc sockets off POSIX")
    assert _grader_config(tmp_path / "w0", sandbox=sandbox).KernelManager.transport == "ipc"


def test_a_course_config_with_another_pipeline_is_refused(tmp_path):
    config = tmp_path / "nbgrader_config.py"
    config.write_text("c = get_config()\n"
                      "c.Autograde.autograde_preprocessors = ['nbgrader.preprocessors.Execute']\n")
    with pytest.raises(pipeline.PipelineError, match="pipeline.configure"):
        nbgrader_config(config, tmp_path, "sqlite://", GradingSettings())
    # no course config at all: the grader sets the pipeline up itself
    bare = nbgrader_config(tmp_path / "absent.py", tmp_path, "sqlite://", GradingSettings())
    assert bare.Autograde.autograde_preprocessors == pipeline.AUTOGRADE

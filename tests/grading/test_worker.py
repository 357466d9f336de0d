"""The worker's pure functions (lecture5.grading.worker): a student's status, why a notebook could
not be graded, the problems named from the execution events, the student's summary page.

The whole worker (nbgrader, sandboxed kernels) runs in test_cli.py's batches; these are the
rules it applies, tested without a kernel.
"""

from __future__ import annotations

import pytest

from lecture5.grading.results import ChapterResult, ChapterState, Status, StudentRecord
from lecture5.grading.worker import (_event_problems, _exit_words, _failure_reason,
                                     _write_student_feedback_summary, status_of)

GRADED = ChapterResult(ChapterState.GRADED, 3.0, 3.0, {"test-return": 3.0})
MISSING = ChapterResult(ChapterState.MISSING, max_score=3.0, why="05_bellman.ipynb is missing")
FAILED = ChapterResult(ChapterState.FAILED, max_score=3.0, why="kernel died in 05_bellman cell #3")


@pytest.mark.parametrize("chapters, problems, status", [
    ({"a": GRADED, "b": GRADED}, [], Status.GRADED),
    ({"a": GRADED}, ["03_return was renamed"], Status.PROBLEMS),
    ({"a": GRADED, "b": MISSING}, [], Status.MISSING),
    ({"a": GRADED, "b": MISSING}, ["timeout in 03_return cell ex-return"], Status.MISSING),
    ({"a": FAILED, "b": MISSING}, [], Status.NOT_GRADABLE),   # a failure outweighs a missing chapter
    ({"a": GRADED, "b": FAILED}, ["anything"], Status.NOT_GRADABLE),
    ({}, [], Status.GRADED),
])
def test_status_of(chapters, problems, status):
    assert status_of(chapters, problems) is status


@pytest.mark.parametrize("code, words", [(-11, " (segmentation fault)"), (139, " (segmentation fault)"),
                                         (-9, " (killed)"), (137, " (killed)"), (-6, " (aborted)"),
                                         (3, " (exit code 3)"), (None, "")])
def test_exit_words(code, words):
    assert _exit_words(code) == words


def test_failure_reason_names_the_last_death_or_hang():
    events = [{"kind": "timeout", "cell": "ex-a"}, {"kind": "died", "cell": "ex-b", "exit": -11}]
    assert _failure_reason("05_bellman", events, "") == \
        "kernel died in 05_bellman cell ex-b (segmentation fault), so 05_bellman could not be graded"
    events = [{"kind": "died", "cell": "ex-b"}, {"kind": "unresponsive", "cell": "#7"}]
    assert _failure_reason("03_return", events, "") == (
        "timeout in 03_return cell #7 and the kernel did not respond to the interrupt, "
        "so 03_return could not be graded")


def test_failure_reason_without_events_quotes_nbgrader_s_last_error():
    log = ("[INFO] converting\n[ERROR] Traceback (most recent call last)\n"
           "[ERROR] first error\n[ERROR] NbGraderException: the notebook is invalid\n")
    assert _failure_reason("03_return", [{"kind": "timeout", "cell": "x"}], log) == \
        "nbgrader could not grade 03_return (NbGraderException: the notebook is invalid)"
    assert _failure_reason("03_return", [], "[INFO] nothing") == "nbgrader could not grade 03_return (see the log)"
    assert len(_failure_reason("03_return", [], "[ERROR] " + "x" * 500)) < 260  # long errors are cut


def test_event_problems_name_each_problem_once_in_order():
    events = [{"kind": "timeout", "cell": "ex-a"}, {"kind": "output", "cell": "#4"},
              {"kind": "timeout", "cell": "ex-a"}, {"kind": "died", "cell": "ex-b"},
              {"kind": "budget", "cell": "#9"}, {"kind": "unresponsive", "cell": "#9"}]
    assert _event_problems("03_return", events) == [
        "timeout in 03_return cell ex-a",
        "huge output in 03_return cell #4 (truncated)",
        "03_return used up its time budget at cell #9, later cells were not run",
        "timeout in 03_return cell #9; the kernel did not respond to the interrupt"]
    assert _event_problems("03_return", []) == []


def test_the_student_summary_page(tmp_path):
    rec = StudentRecord("alice", Status.NOT_GRADABLE, None, 9.0, problems=["kernel died in 05_bellman"],
                        chapters={"03_return": ChapterResult(ChapterState.GRADED, 2.5, 3.0, {}),
                                  "05_bellman": FAILED, "06_cloning": MISSING})
    _write_student_feedback_summary(tmp_path / "alice", rec)
    lines = (tmp_path / "alice" / "summary.txt").read_text(encoding="utf-8").splitlines()
    assert lines[:3] == ["Lecture 5 — grading summary for alice", "status: not-gradable", "score: - / 9.0"]
    assert lines[4:7] == ["  03_return: 2.5 / 3", "  05_bellman: failed", "  06_cloning: missing"]
    assert lines[-2:] == ["notes from the grader:", "  - kernel died in 05_bellman"]

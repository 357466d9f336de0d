"""The hidden tests of every chapter on their own, without the self-checks in front of them.

In a grade cell the visible self-check runs first, so a wrong answer usually fails
there and the hidden tests are never reached. TAs grade on the hidden tests, though.
This module runs, in-process, each master top to bottom the way a kernel would, with
every grade cell cut down to its hidden tests: against the master's answers all of them
must pass, and against every wrong answer in ``tests/wrong_answers/`` the hidden tests
of that answer's grade cell must fail, and no grade cell before it may (a later
exercise may build on it).
"""

from __future__ import annotations

import os

import pytest

from tests import course_grading as CG
from lecture5 import course
from tests.checks.inprocess import run_hidden as _run

CHAPTERS = [p.stem for p in course.masters()]


@pytest.fixture(autouse=True)
def _no_grader_env():
    saved = os.environ.get("NBGRADER_EXECUTION")
    yield
    if saved is None:
        os.environ.pop("NBGRADER_EXECUTION", None)
    else:
        os.environ["NBGRADER_EXECUTION"] = saved


@pytest.mark.parametrize("stem", CHAPTERS)
def test_master_answers_pass_every_hidden_test(stem):
    failures, graded = _run(stem, {})
    assert graded, f"{stem} has no grade cells"
    assert failures == {}


def _wrong_cases():
    for stem in CHAPTERS:
        for label, replacements in CG.wrong_answers(stem).items():
            yield pytest.param(stem, replacements, id=f"{stem}-{label}")


@pytest.mark.parametrize("stem, replacements", list(_wrong_cases()))
def test_hidden_tests_alone_reject_each_wrong_answer(stem, replacements):
    failures, graded = _run(stem, replacements)
    failed_answers = {answer for answer, _ in failures.values()}
    for answer_id in replacements:
        assert answer_id in failed_answers, f"the hidden tests accept the wrong answer for {answer_id}"
    # A wrong answer costs its own grade cell; it may cost a later exercise that builds on it
    # (chapter 0's break-even is found with the student's own trip_score), never an earlier one.
    failing = [i for i, grade_id in enumerate(graded) if grade_id in failures]
    own = [i for i in failing if failures[graded[i]][0] in replacements]
    assert min(failing) == min(own), failures

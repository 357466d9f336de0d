"""tests/grading/combined.py: which wrong answers share an nbgrader submission in test_properties.

Whether each member is graded in its combination as it is alone is proven by running them
(``test_properties.py::test_combined_wrong_answers_grade_as_each_alone``, in the nbgrader
tier); these tests hold the plan to its rules and show that the rules see real dependencies.
"""

from __future__ import annotations

import pytest

from lecture5 import course
from tests import course_grading as CG
from tests.checks.inprocess import run_hidden
from tests.grading import combined

CHAPTERS = [p.stem for p in course.masters()]


@pytest.mark.parametrize("stem", CHAPTERS)
def test_every_wrong_answer_is_in_one_submission_and_members_cannot_reach_each_other(stem):
    groups = combined.plan(stem)
    labels = [label for group in groups for label in group]
    assert sorted(labels) == sorted(CG.wrong_answers(stem)), "a wrong answer is in no submission, or in two"
    assert all(len(g) == 1 for g in groups[:combined.SINGLE]), "the override attack's answers are not alone"
    by_label = {m.label: m for m in combined.members(stem)}
    for group in groups:
        members = [by_label[label] for label in group]
        assert [m.start for m in members] == sorted(m.start for m in members)
        for i, earlier in enumerate(members):
            for later in members[i + 1:]:
                assert not earlier.overlaps(later), (earlier, later)
                assert not combined.reach(stem, earlier, later), (earlier, later)


def test_combining_saves_submissions():
    alone = sum(len(CG.wrong_answers(stem)) for stem in CHAPTERS)
    together = sum(len(combined.plan(stem)) for stem in CHAPTERS)
    assert together < 0.6 * alone, (together, alone)


def _member(stem, cell, k=0):
    return [m for m in combined.members(stem) if cell in m.replacements][k]


def test_reach_follows_names_functions_and_the_graders_memory():
    # a later exercise calls the earlier one's function
    assert "bellman_backup" in combined.reach("05_bellman", _member("05_bellman", "ex-backup"),
                                              _member("05_bellman", "ex-policy-eval"))
    # a later grade cell recalls what the earlier exercise's grade cell remembered
    found = combined.reach("02_policy_trajectory", _member("02_policy_trajectory", "ex-sample-trajectory"),
                           _member("02_policy_trajectory", "ex-p-hat"))
    assert any(f.startswith("recall(") for f in found), found
    # two multiple-choice answers share nothing
    assert not combined.reach("10_cheat_sheet", _member("10_cheat_sheet", "st-chain"), _member("10_cheat_sheet", "st-iid"))


def test_changed_names_include_objects_changed_in_place():
    source = "rng.random()\nx, y = 1, 2\nd['k'] = 2\nobj.attr.inner = 3\nimport numpy as np\nprint(z)"
    assert combined._changed(source) == {"rng", "x", "y", "d", "obj"}
    assert combined._reads("def f():\n    return g(h)\n") == {"g", "h"}


def test_a_pair_the_plan_keeps_apart_is_graded_differently_together(monkeypatch):
    """The in-process proof can fail: 02's sampler, wrong, and p̂, wrong, in one notebook: p̂'s grade
    cell then fails for want of the sampler's remembered result, not for its own mistake."""
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    stem = "02_policy_trajectory"
    earlier, later = _member(stem, "ex-sample-trajectory"), _member(stem, "ex-p-hat")
    assert combined.reach(stem, earlier, later)
    together, _ = run_hidden(stem, combined.combined_replacements(stem, (earlier.label, later.label)))
    alone, _ = run_hidden(stem, CG.wrong_answers(stem)[later.label])
    assert [combined.outcome(together.get(g)) for g in later.own] != [combined.outcome(alone.get(g)) for g in later.own]

"""Self-checks of chapter 10 (the cheat sheet's self-test), ``lecture5.checks.ch10``: the self-checks hint without revealing, and the hidden tests catch every wrong answer.

The second half runs, in-process and fast, the hidden-test part of every grade
cell of the master: against the master's answers (all must pass) and
against each wrong answer in ``tests/wrong_answers/`` (the hidden tests of the
replaced answer's grade cell must fail) — the tests TAs grade on, without the
self-check in front of them."""

from __future__ import annotations

import pytest

from tests import course_grading as CG
from tests.checks.hints import assert_hint_hides
from tests.checks.inprocess import hidden_failures as _run
from lecture5 import course, notebook
from lecture5.checks import CheckFailed, answer_hash, ch10


def _message(excinfo):
    return str(excinfo.value)


_SELF_TEST = {  # grade_id: (check, right answer, wrong answers)
    "st-chain": (ch10.check_chain_value, 0.46, [0.7, 0.8, 0.64, 0.56, 0.40, 1.0, -0.3, 0.5]),
    "st-iid": (ch10.check_iid, "a", ["b", "c", "d"]),
    "st-markov": (ch10.check_markov, "b", ["a", "c", "d"]),
    "st-gamma": (ch10.check_gamma, "a", ["b", "c", "d"]),
    "st-bound": (ch10.check_bound_ratio, 4, [1, 16, 0.25, 2, 8]),
    "st-return-bound": (ch10.check_return_bound, 10, [5, 8, 15, 2, 0.4, 20]),
    "st-bc-rl": (ch10.check_bc_vs_rl, "b", ["a", "c", "d"]),
    "st-dagger": (ch10.check_dagger, "a", ["b", "c", "d"]),
}


@pytest.mark.parametrize("grade_id", sorted(_SELF_TEST))
def test_self_test_items(grade_id, capsys):
    check, right, wrongs = _SELF_TEST[grade_id]
    check(right)
    assert "passed" in capsys.readouterr().out
    for wrong in wrongs:
        with pytest.raises(CheckFailed) as excinfo:
            check(wrong)
        msg = _message(excinfo)
        if isinstance(right, str):
            assert f"{right})" not in msg and f"'{right}'" not in msg
        else:
            assert_hint_hides(msg, right, allowed=[wrong])
    with pytest.raises(NotImplementedError):
        check(None)


def test_every_self_test_item_has_a_check_and_a_grade_cell():
    nb = notebook.load(course.SOURCE / "10_cheat_sheet.ipynb")
    answers = notebook.grade_ids(nb, roles=[notebook.ANSWER])
    grades = {c.grade_id: c.points for c in notebook.cells(nb) if c.is_grade}
    assert sorted(answers) == sorted(ch10.ITEMS) == sorted(_SELF_TEST)
    for gid, (_, points) in ch10.ITEMS.items():
        assert grades["test-" + gid] == points


def test_hashes_in_the_checks_are_of_the_right_answers():
    assert answer_hash(0.46, 2, salt="Self-test 1") == "e629ba3c6f4c5ea4"
    assert answer_hash(4, 2, salt="Self-test 5") == "f6d415e02bc0b447"
    assert answer_hash(10, 2, salt="Self-test 6") == "846fa0b8226abdc3"


# --------------------------------------------------------------------------- hidden tests, in process



@pytest.mark.parametrize("stem", ["10_cheat_sheet"])
def test_hidden_tests_pass_on_the_master(stem):
    assert _run(stem, {}) == set()


@pytest.mark.parametrize("stem,label", [(s, label) for s in ("10_cheat_sheet",)
                                        for label in sorted(CG.wrong_answers(s))])
def test_hidden_tests_catch_each_wrong_answer(stem, label):
    replacements = CG.wrong_answers(stem)[label]
    failed = _run(stem, replacements)
    assert set(replacements) <= failed, f"hidden tests pass the wrong answer {label}"

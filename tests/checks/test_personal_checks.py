"""The self-checks of the personal items: right for one's own numbers only, hints without values."""

from __future__ import annotations

import pytest

from lecture5 import personal
from lecture5.checks import CheckFailed, ch02, ch03, ch04, ch05, ch06, ch08, ch09

from tests.checks.hints import assert_hint_hides
from tests.library.test_personal import GRADED

CHECKS = {"Exercise 2.4": (ch02.check_my_trajectory, ch02._TRAJECTORY_MISTAKES, 4),
          "Exercise 3.3": (ch03.check_my_return, ch03._CORRIDOR_MISTAKES, 3),
          "Exercise 4.2": (ch04.check_my_chain, ch04._CHAIN_MISTAKES, 3),
          "Exercise 5.4a": (ch05.check_my_sweep_B, ch05._SWEEP_B_MISTAKES, 3),
          "Exercise 5.4b": (ch05.check_my_sweep_A, ch05._SWEEP_A_MISTAKES, 3),
          "Exercise 6.4": (ch06.check_my_weight, ch06._WEIGHT_MISTAKES, 3),
          "Exercise 8.4a": (ch08.check_my_bound, ch08._BOUND_MISTAKES, 3),
          "Exercise 8.4b": (ch08.check_my_last_step, ch08._LAST_STEP_MISTAKES, 3),
          "Exercise 9.3a": (ch09.check_my_pairs, ch09._PAIRS_MISTAKES, 0),
          "Exercise 9.3b": (ch09.check_my_gain, ch09._GAIN_MISTAKES, 3)}
LOGINS = ["alice", "bob", "jdoe", "Zoë O'Brien", "s1234567", "t.student@uni.edu"]


def _hide_tol(decimals, want):
    """The oracle's tolerance for a hint: the check's own, except for a count (0 decimals), where the
    oracle's scaling by the value would let it hear 8 in "Exercise 9.3a"; a count is shown only as itself."""
    return 0.5 * 10 ** -decimals if decimals else 0.25 / max(1.0, abs(want))


def _want(label, login):
    item, f = GRADED[label]
    return f(personal.numbers(item, login))


@pytest.mark.parametrize("label", list(CHECKS))
@pytest.mark.parametrize("login", LOGINS)
def test_the_check_passes_ones_own_number_rounded_and_fails_a_classmates(label, login, monkeypatch, capsys):
    check, _, decimals = CHECKS[label]
    monkeypatch.setenv("LECTURE5_STUDENT", login)
    check(round(_want(label, login), decimals))
    assert f"Right for your numbers ({personal.key(login)})" in capsys.readouterr().out
    other = _want(label, "classmate-" + login)
    if abs(other - _want(label, login)) > 10 ** -decimals:
        with pytest.raises(CheckFailed) as info:
            check(round(other, decimals))
        assert_hint_hides(str(info.value), _want(label, login), tol=_hide_tol(decimals, _want(label, login)),
                          allowed=_given(label, login))


def _given(label, login):
    """The numbers the printout gives the student (a hint may repeat them)."""
    item, _ = GRADED[label]
    out = []
    for v in personal.numbers(item, login).values.values():
        out += list(v) if isinstance(v, tuple) and all(isinstance(x, (int, float)) for x in v) else (
            [v] if isinstance(v, (int, float)) else [])
    return out


@pytest.mark.parametrize("label", list(CHECKS))
def test_each_slip_gets_its_hint_and_no_hint_shows_the_answer(label, monkeypatch):
    check, mistakes, decimals = CHECKS[label]
    seen = 0
    for login in LOGINS:
        monkeypatch.setenv("LECTURE5_STUDENT", login)
        n, want = personal.numbers(GRADED[label][0], login), _want(label, login)
        for hint, compute in mistakes:
            wrong = compute(n)
            if wrong is None or abs(wrong - want) <= 0.5 * 10 ** -decimals + 1e-9:
                continue
            with pytest.raises(CheckFailed) as info:
                check(wrong)
            message = str(info.value)
            assert "not yet" in message
            assert_hint_hides(message, want, tol=_hide_tol(decimals, want), allowed=_given(label, login))
            seen += 1
    assert seen >= len(mistakes)


@pytest.mark.parametrize("label", list(CHECKS))
def test_blank_is_not_answered_and_no_login_says_how_to_set_one(label, monkeypatch, tmp_path):
    check, _, _ = CHECKS[label]
    with pytest.raises(NotImplementedError):
        check(None)
    monkeypatch.delenv("LECTURE5_STUDENT", raising=False)
    monkeypatch.delenv("JUPYTERHUB_USER", raising=False)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(CheckFailed, match="No login is set"):
        check(0.5)


# -- the hidden tests agree with the self-checks on what a right answer is -------------------

def _personal_grade_cells():
    from lecture5 import course, notebook
    from tests.grading.test_personal_grading import PERSONAL

    for path in course.masters():
        master = notebook.load(path)
        for answer_id, (name, label, decimals) in PERSONAL.items():
            try:
                cell = notebook.find(master, "test-" + answer_id[len("q-"):])
            except KeyError:
                continue
            yield pytest.param(answer_id, name, label, decimals, "\n".join(cell.lines(notebook.HIDDEN)),
                               id=f"{path.stem}-{label}")


@pytest.mark.parametrize("answer_id, name, label, decimals, hidden", list(_personal_grade_cells()))
def test_the_hidden_tests_take_every_answer_rounded_as_asked(answer_id, name, label, decimals, hidden,
                                                              monkeypatch):
    """An honest student types their number rounded as the exercise asks; the grade cell's hidden
    tests must take it for every login, also when the exact value sits half a unit between two
    roundings (dana's chain: V = 2.1875, typed 2.188, was refused while the self-check passed)."""
    from tests.grading.test_personal_grading import _typed

    logins = [f"student{i}" for i in range(150)] + ["dana", "alice", "bob"]
    refused = []
    for login in logins:
        monkeypatch.setenv("LECTURE5_STUDENT", login)
        ns = {}
        exec(_typed(login, answer_id), ns)  # noqa: S102 — the typed answer, e.g. "G_mine = 1.234"
        try:
            exec(hidden, ns)  # noqa: S102 — the master's hidden tests, as the grader runs them
        except AssertionError as exc:
            refused.append((login, ns[name], str(exc)))
    assert not refused, refused[:5]

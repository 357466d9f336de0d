"""Self-checks of chapter 6 (behavior cloning), ``lecture5.checks.ch06``: right answers pass, each typical mistake gets its hint,
and no message ever contains the expected answer."""


import re
import numpy as np
import pytest

import lecture5 as l5
from lecture5.checks import ch06
from tests import course_grading as CG
from tests.checks.hints import fails_with
from tests.checks.inprocess import hidden_scores as _hidden_scores


def _phi(S):
    S = np.asarray(S, dtype=float)
    return np.column_stack([S[:, 0], S[:, 1], np.ones(len(S))])


def good_fit(states, actions):
    return np.linalg.lstsq(_phi(states), np.asarray(actions, dtype=float), rcond=None)[0]


@pytest.fixture(scope="module")
def demos():
    return l5.lane.demo_data()


@pytest.fixture(scope="module")
def reference(demos):
    """The clone's weights and its RMSE on the off-band test states (exercises 6.1 and 6.2)."""
    w = l5.fit_bc(l5.lane_features(demos.states), demos.actions)
    T = l5.lane.off_lane_states()
    err = l5.lane_features(T) @ w - l5.expert_action(T)
    return {"w": w, "rmse": float(np.sqrt(np.mean(err ** 2)))}


# --- chapter 6 --------------------------------------------------------------------------------

def test_right_answers_pass(reference, capsys):
    ch06.check_fit_clone(good_fit)
    ch06.check_clone_faults(RIGHT_FAULTS)
    ch06.check_rmse_off_band(reference["rmse"])
    ch06.check_quiz("a")
    ch06.check_quiz(" (A) ")
    assert capsys.readouterr().out.count("passed") == 5


def test_unanswered_raise_not_implemented():
    def stub(*args):
        raise NotImplementedError()
    for check, value in ((ch06.check_fit_clone, stub), (ch06.check_clone_faults, None),
                         (ch06.check_rmse_off_band, None), (ch06.check_quiz, None)):
        with pytest.raises(NotImplementedError):
            check(value)


@pytest.mark.parametrize("fit, hint", [
    (lambda S, a: np.linalg.lstsq(np.asarray(S)[:, :1], a, rcond=None)[0], "1 weight"),
    (lambda S, a: np.linalg.lstsq(np.asarray(S), a, rcond=None)[0], "bias"),
    (lambda S, a: np.linalg.lstsq(_phi(S), -np.asarray(a), rcond=None)[0], "wrong sign"),
    (lambda S, a: np.linalg.lstsq(_phi(S)[:, [2, 0, 1]], a, rcond=None)[0], "order"),
    (lambda S, a: np.linalg.lstsq(_phi(S), a, rcond=None), "tuple"),
    (lambda S, a: np.append(np.linalg.lstsq(np.asarray(S), a, rcond=None)[0], 0.0), "squared error"),
    (lambda S, a: l5.fit_bc(l5.lane_features(S), a), "lecture5's own code"),
    (lambda S, a: None, "return"),
    (lambda S, a: 1 / 0, "ZeroDivisionError"),
])
def test_fit_clone_mistakes_get_their_hint(fit, hint, reference):
    fails_with(ch06.check_fit_clone, fit, hint=hint, secrets=reference["w"])


RIGHT_FAULTS = {"A": "swap", "B": "none", "C": "bias"}


@pytest.mark.parametrize("answer, hint", [
    ({"A": "bias", "B": "none", "C": "swap"}, r"Panel A is not 'bias'.*Panel C is not 'swap'.*1 of 3"),
    ({"A": "none", "B": "bias", "C": "swap"}, r"Panel A is not 'none'.*0 of 3"),
    ({"A": "swap", "B": "none", "C": "swap"}, "exactly one panel"),
    ({"A": "swap", "B": "none"}, "exactly the keys"),
    ({"A": "swap", "B": "none", "C": "offset"}, "not a label"),
    ({"A": "swap", "B": None, "C": "bias"}, "are strings"),
    (["swap", "none", "bias"], "must be a dict"),
])
def test_clone_faults_mistakes_get_their_hint(answer, hint):
    msg = fails_with(ch06.check_clone_faults, answer, hint=hint)
    # a hint says what a wrong label looks like, never which panel shows it
    for panel, fault in RIGHT_FAULTS.items():
        assert f"panel {panel} is '{fault}'" not in msg.lower()


def test_clone_faults_accept_what_the_hidden_test_accepts(capsys):
    ch06.check_clone_faults({" a ": "SWAP", "b": " none", "C": "(bias)"})
    assert "passed" in capsys.readouterr().out


def test_the_figure_shows_each_fault_once_and_the_answer_key_matches_it(demos):
    panels = l5.cloning.mystery_clones(demos.states, demos.actions)
    shown = []
    for actions in panels:
        shown.append([f for f in l5.cloning.CLONE_FAULTS
                      if np.allclose(actions, l5.cloning.faulty_clone_actions(demos.states, demos.actions, f))])
    assert [s[0] for s in shown] == [RIGHT_FAULTS[p] for p in "ABC"]
    from lecture5.checks import answer_hash
    assert ch06._FAULTS == {p: answer_hash(f, salt=f"Exercise 6.2 panel {p}") for p, f in RIGHT_FAULTS.items()}


@pytest.mark.parametrize("which, hint", [
    ("on-demos", "demonstrated states"), ("mse", "square root"), ("mae", "absolute"),
    ("other", "sqrt"), ("string", "single number"),
])
def test_rmse_mistakes_get_their_hint(which, hint, demos, reference):
    w = reference["w"]
    T = l5.lane.off_lane_states()
    err = _phi(T) @ w - l5.expert_action(T)
    value = {"on-demos": float(np.sqrt(np.mean((_phi(demos.states) @ w - demos.actions) ** 2))),
             "mse": float(np.mean(err ** 2)), "mae": float(np.mean(np.abs(err))),
             "other": 1.0, "string": "1.86"}[which]
    fails_with(ch06.check_rmse_off_band, value, hint=hint, secrets=[reference["rmse"]])


@pytest.mark.parametrize("letter", ["b", "c", "d"])
def test_quiz6_wrong_letters_hint_without_naming_the_answer(letter):
    msg = fails_with(ch06.check_quiz, letter, hint=re.escape(ch06._QUIZ_FEEDBACK[letter]))
    assert "(a)" not in msg.lower() and " a)" not in msg.lower()


def test_quiz_hashes_are_the_right_letters():
    from lecture5.checks import answer_hash
    assert ch06._QUIZ == answer_hash("a", salt="Chapter 6 question")


# --- the hidden tests themselves, run in-process (fast; nbgrader proves the same in test_grading_properties) ---


@pytest.mark.parametrize("stem", ["06_behavior_cloning"])
def test_hidden_tests_pass_the_master_and_fail_every_wrong_answer(stem, monkeypatch):
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    full, checked_by = _hidden_scores(stem)
    assert all(full.values()), full
    for label, replacements in CG.wrong_answers(stem).items():
        scores, _ = _hidden_scores(stem, replacements)
        assert sum(scores.values()) < sum(full.values()), f"{label} earns full marks"
        for grade_id in replacements:
            test_id = checked_by[grade_id]
            assert scores[test_id] == 0, f"{label}: the hidden tests of {test_id} pass a wrong answer"


# --- no double penalty: a wrong 6.1 costs 6.1's points only ------------------------------------------

def _fit_from_source(source):
    ns = {"np": np, "l5": l5}
    exec(source, ns)
    return ns["fit_clone"]


def _three_weights(fit, demos):
    try:
        w = np.asarray(fit(demos.states.copy(), demos.actions.copy()), dtype=float)
    except Exception:  # noqa: BLE001
        return None
    return w if w.shape == (3,) else None


@pytest.mark.parametrize("whole_cell", [False, True], ids=["hidden-only", "whole-grade-cell"])
def test_a_wrong_fit_clone_loses_only_the_points_of_exercise_6_1(whole_cell, demos, monkeypatch):
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    stem = "06_behavior_cloning"
    full, _ = _hidden_scores(stem, whole_cell=whole_cell)
    usable = 0
    for label, replacements in CG.wrong_answers(stem).items():
        if set(replacements) != {"ex-fit-clone"}:
            continue
        w = _three_weights(_fit_from_source(replacements["ex-fit-clone"]), demos)
        scores, _ = _hidden_scores(stem, replacements, whole_cell=whole_cell)
        assert scores["test-fit-clone"] == 0, f"{label} keeps the points of 6.1"
        if w is None:
            # fit_clone returns no 3 weights, so the student's own Φ @ w of 6.2 cannot run: nothing to grade
            continue
        usable += 1
        assert scores == {**full, "test-fit-clone": 0}, f"{label}: a wrong 6.1 costs points elsewhere: {scores}"
    assert usable >= 6   # the wrong sign, the column order, the expert's gains, ridge, padding, the library


def test_a_wrong_fit_clone_and_a_wrong_answer_lose_both(monkeypatch):
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    stem = "06_behavior_cloning"
    full, _ = _hidden_scores(stem, whole_cell=True)
    wrong = CG.wrong_answers(stem)
    scores, _ = _hidden_scores(stem, wrong["fit-wrong-sign-and-faults-exchanged"], whole_cell=True)
    assert scores == {**full, "test-fit-clone": 0, "test-clone-faults": 0}
    scores, _ = _hidden_scores(stem, wrong["fit-bias-first-and-rmse-without-sqrt"], whole_cell=True)
    assert scores == {**full, "test-fit-clone": 0, "test-rmse-off-band": 0}


def _wrong_sign_fit(S, a):
    return -good_fit(S, a)


def test_check_6_3_accepts_the_students_own_weights(demos, reference, capsys):
    w = _wrong_sign_fit(demos.states, demos.actions)
    T = l5.lane.off_lane_states()
    own_rmse = float(np.sqrt(np.mean((_phi(T) @ w - l5.expert_action(T)) ** 2)))
    assert abs(own_rmse - reference["rmse"]) > 0.1   # the wrong fit really changes the answer
    ch06.check_rmse_off_band(own_rmse, _wrong_sign_fit)
    out = capsys.readouterr().out
    assert out.count("passed") == 1 and out.count("Exercise 6.1") == 1   # and they are told why
    # the right value still passes, with or without the student's function
    ch06.check_rmse_off_band(reference["rmse"], good_fit)
    ch06.check_rmse_off_band(reference["rmse"], _wrong_sign_fit)
    # without the function, only the least-squares answer passes
    fails_with(ch06.check_rmse_off_band, own_rmse, hint="sqrt")
    # mistakes of 6.3 itself are still caught on the student's own weights
    own_mse = float(np.mean((_phi(T) @ w - l5.expert_action(T)) ** 2))
    fails_with(ch06.check_rmse_off_band, own_mse, _wrong_sign_fit, hint="square root",
                secrets=[reference["rmse"]])


def test_check_6_3_explains_an_answer_missing_because_of_6_1():
    def tuple_fit(S, a):
        return np.linalg.lstsq(_phi(S), a, rcond=None)

    def stub(S, a):
        raise NotImplementedError()
    fails_with(ch06.check_rmse_off_band, None, tuple_fit, hint="Exercise 6.1 pass first")
    with pytest.raises(NotImplementedError):
        ch06.check_rmse_off_band(None, stub)
    with pytest.raises(NotImplementedError):
        ch06.check_rmse_off_band(None, good_fit)

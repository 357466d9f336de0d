"""Self-checks of chapter 5 (Bellman), ``lecture5.checks.ch05``: right answers pass, typical mistakes get their own hint,
and no failure message ever contains the expected value."""

from __future__ import annotations

import numpy as np
import pytest

import lecture5 as l5
from lecture5.checks import CheckFailed, answer_hash, ch05
from tests.checks.hints import assert_hint_hides, failure


# --------------------------------------------------------------------------- numbers typed by hand

HAND = [
    (ch05.check_hand_VB, 1.0, {0.9: "not discounted", 0.0: "also counts the reward", -0.1: "pays +1.0 instead",
                               1.9: "terminal"}),
    (ch05.check_hand_VA, 0.8, {0.9: "forgot γ", 0.81: "discounted the step cost", 0.72: "multiplied by γ twice",
                               -0.1: "initial guess", -0.19: "already includes", 1.0: "That is V(B)"}),
]


@pytest.mark.parametrize("check, right, hints", HAND, ids=["V_B", "V_A"])
def test_hand_answers_pass_and_typical_mistakes_get_their_hint(check, right, hints, capsys):
    check(right)
    check(right + 0.0004)  # rounds to the same 3 decimals
    assert "passed" in capsys.readouterr().out
    for wrong, words in hints.items():
        message = failure(check, wrong)
        assert words in message, (wrong, message)
        assert_hint_hides(message, right, allowed=[0.1, 0.9, 1.0, 0.0, 0.2, 3, 4])


@pytest.mark.parametrize("check, right", [(c, r) for c, r, _ in HAND], ids=["V_B", "V_A"])
def test_no_hand_check_message_reveals_the_answer(check, right):
    for wrong in np.round(np.linspace(-1.0, 2.0, 301), 3):
        if abs(wrong - right) < 5e-4:
            continue
        message = failure(check, float(wrong))
        assert_hint_hides(message, right, allowed=[0.1, 0.9, 1.0, 0.0, 0.2, 3, 4, 0, 1, 2, wrong])


@pytest.mark.parametrize("check", [ch05.check_hand_VB, ch05.check_hand_VA])
def test_hand_checks_raise_not_implemented_on_none_and_reject_non_numbers(check):
    with pytest.raises(NotImplementedError):
        check(None)
    assert "single number" in failure(check, "0.458")
    assert "single number" in failure(check, [0.458])


# --------------------------------------------------------------------------- chapter questions

QUIZZES = [(ch05.check_quiz, "d")]


@pytest.mark.parametrize("check, right", QUIZZES, ids=["ch5"])
def test_quiz_explains_once_right_and_hints_without_naming_the_answer(check, right, capsys):
    check(right)
    check(f" ({right.upper()}) ")
    out = capsys.readouterr().out
    assert "passed" in out and len(out) > 60, "the explanation is shown after a right answer"
    for wrong in "abcd".replace(right, ""):
        message = failure(check, wrong)
        assert f"{right})" not in message and f"'{right}'" not in message and f'"{right}"' not in message
        assert "passed" not in message
    assert "one letter" in failure(check, "e")
    with pytest.raises(NotImplementedError):
        check(None)


def test_quiz_answers_are_stored_only_as_hashes():
    assert ch05._QUIZ == answer_hash("d", salt="Chapter 5 question")


# --------------------------------------------------------------------------- exercises 5.2 and 5.3

def good_backup(mdp, policy, V, gamma):
    V = np.asarray(V, dtype=float)
    out = np.zeros(mdp.n_states)
    for s in range(mdp.n_states):
        if not mdp.terminal[s]:
            out[s] = sum(policy[s, a] * (mdp.R[s, a] + gamma * mdp.P[s, a] @ V) for a in range(mdp.n_actions))
    return out


def _vec_backup(mdp, policy, V, gamma, *, hold=True, g=None, in_place=False):
    g = gamma if g is None else g
    r_pi = (policy * mdp.R).sum(axis=1)
    P_pi = np.einsum("sa,sat->st", policy, mdp.P)
    out = r_pi + g * P_pi @ np.asarray(V, dtype=float)
    if hold:
        out[mdp.terminal] = 0.0
    return out


def _in_place(mdp, policy, V, gamma):
    V = np.array(V, dtype=float)
    for s in range(mdp.n_states):
        V[s] = 0.0 if mdp.terminal[s] else sum(
            policy[s, a] * (mdp.R[s, a] + gamma * mdp.P[s, a] @ V) for a in range(mdp.n_actions))
    return V


def _mutates(mdp, policy, V, gamma):
    V[:] = _vec_backup(mdp, policy, V, gamma)
    return V


WRONG_BACKUPS = {
    "in place": _in_place,
    "Terminal states must stay at 0": lambda m, p, V, g: _vec_backup(m, p, V, g, hold=False),
    "γ is missing": lambda m, p, V, g: _vec_backup(m, p, V, g, g=1.0),
    "one fixed action": lambda m, p, V, g: np.where(m.terminal, 0.0, m.R[:, -1] + g * np.einsum(
        "sa,sat->st", p, m.P) @ V),
    "without the policy's weights": lambda m, p, V, g: np.where(m.terminal, 0.0, m.R.max(axis=1) + g * np.einsum(
        "sa,sat->st", p, m.P) @ V),
    "reward of this step too": lambda m, p, V, g: g * _vec_backup(m, p, V, 1.0),
    "returns V unchanged": lambda m, p, V, g: np.array(V, dtype=float),
    "changed the V it was given": _mutates,
    "shape": lambda m, p, V, g: _vec_backup(m, p, V, g)[:-1],
    "calls lecture5.evaluation": lambda m, p, V, g: l5.bellman_backup(m, p, V, g),
}


def test_backup_check_passes_loops_and_numpy(capsys):
    ch05.check_backup(good_backup)
    ch05.check_backup(_vec_backup)
    assert capsys.readouterr().out.count("passed") == 2


@pytest.mark.parametrize("words", list(WRONG_BACKUPS))
def test_backup_check_names_the_mistake_and_hides_the_values(words):
    message = failure(ch05.check_backup, WRONG_BACKUPS[words])
    assert words in message, message
    expected = [v for _, m, p, V, g in ch05._backup_cases() for v in l5.bellman_backup(m, p, V, g)
                if abs(v) > 1e-9]
    inputs = [x for _, m, p, V, g in ch05._backup_cases() for x in list(V) + [g]] + [70, 30, 6, 3, 4, 1.5, 2, 1]
    assert_hint_hides(message, *expected, allowed=inputs)


def good_evaluation(mdp, policy, gamma, tol=1e-10):
    V = np.zeros(mdp.n_states)
    while True:
        V_new = good_backup(mdp, policy, V, gamma)
        if np.max(np.abs(V_new - V)) < tol:
            return V_new
        V = V_new


def _fixed(k):
    def evaluation(mdp, policy, gamma, tol=1e-10):
        V = np.zeros(mdp.n_states)
        for _ in range(k):
            V = good_backup(mdp, policy, V, gamma)
        return V
    return evaluation


WRONG_EVALUATIONS = {
    "fixed 5 sweep": _fixed(5),
    "fixed 10 sweep": _fixed(10),
    "starting guess": lambda m, p, g, tol=1e-10: np.zeros(m.n_states),
    "still sweeps all the way": lambda m, p, g, tol=1e-10: good_evaluation(m, p, g, 1e-12),
    "calls lecture5.evaluation": lambda m, p, g, tol=1e-10: l5.policy_evaluation(m, p, g, tol),
    "not the fixed point": lambda m, p, g, tol=1e-10: good_evaluation(m, p, g * 0.9, tol),
}


def test_policy_evaluation_check_passes_a_correct_loop(capsys):
    ch05.check_policy_evaluation(good_evaluation)
    assert "passed" in capsys.readouterr().out


@pytest.mark.parametrize("words", list(WRONG_EVALUATIONS))
def test_policy_evaluation_check_names_the_mistake_and_hides_the_values(words):
    message = failure(ch05.check_policy_evaluation, WRONG_EVALUATIONS[words])
    assert words in message, message
    m10 = l5.hallway(10)
    expected = [v for v in l5.evaluate_exact(m10, l5.toward_dock(m10), 0.9).tolist() +
                l5.evaluate_exact(m10, l5.mdp.lean_toward_dock(m10, 0.8), 0.95).tolist() if abs(v) > 1e-9]
    assert_hint_hides(message, *expected, allowed=[10, 0.9, 0.95, 80, 20, 4, 1e-10, 0.05, 5, 1, 0.5])


def test_the_practice_mdp_needs_terminal_values_held_at_zero():
    mdp = l5.mdp.practice_mdp()
    policy = np.array([[0.3, 0.7], [0.6, 0.4], [0.5, 0.5], [1.0, 0.0]])
    V = np.array([1.0, -2.0, 0.5, 1.5])
    held = l5.bellman_backup(mdp, policy, V, 0.7)
    assert held[3] == 0.0 and _vec_backup(mdp, policy, V, 0.7, hold=False)[3] != 0.0


def test_policy_evaluation_is_checked_with_a_correct_backup_swapped_in(capsys):
    namespace = {"np": np}
    exec("def bellman_backup(mdp, policy, V, gamma):\n    return np.asarray(V) * 0.0 + 42.0\n"
         "def policy_evaluation(mdp, policy, gamma, tol=1e-10):\n"
         "    V = np.zeros(mdp.n_states)\n"
         "    while True:\n"
         "        V_new = bellman_backup(mdp, policy, V, gamma)\n"
         "        if np.max(np.abs(V_new - V)) < tol:\n"
         "            return V_new\n"
         "        V = V_new\n", namespace)
    broken = namespace["bellman_backup"]
    ch05.check_policy_evaluation(namespace["policy_evaluation"])
    assert "passed" in capsys.readouterr().out
    assert namespace["bellman_backup"] is broken, "the student's own backup is put back afterwards"
    with pytest.raises(CheckFailed):
        ch05.check_backup(broken)

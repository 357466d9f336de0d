"""Self-checks of chapters 3–5: right answers pass, typical mistakes get their own hint,
and no failure message ever contains the expected value.
"""

from __future__ import annotations


import numpy as np
import pytest

import lecture5 as l5
from lecture5 import course, notebook
from lecture5.checks import CheckFailed, answer_hash, ch03, ch04, ch05
from lecture5._spy import library_calls
from tests.checks.hints import assert_hint_hides

def _fails(check, *args):
    with pytest.raises(CheckFailed) as info:
        check(*args)
    return str(info.value)


# --------------------------------------------------------------------------- numbers typed by hand

HAND = [
    (ch03.check_hand_return, 0.458, {0.7: "plain sum", 0.412: "exponent start at 1", 0.429: "but not the step costs",
                                     0.385: "γ^3, not γ^4", 0.729: "only the dock", 0.756: "largest weight to the last",
                                     1.0: "signs", -0.271: "left out the dock"}),
    (ch05.check_hand_VB, 1.0, {0.9: "not discounted", 0.0: "also counts the reward", -0.1: "pays +1.0 instead",
                               1.9: "terminal"}),
    (ch05.check_hand_VA, 0.8, {0.9: "forgot γ", 0.81: "discounted the step cost", 0.72: "multiplied by γ twice",
                               -0.1: "initial guess", -0.19: "already includes", 1.0: "That is V(B)"}),
]


@pytest.mark.parametrize("check, right, hints", HAND, ids=["G", "V_B", "V_A"])
def test_hand_answers_pass_and_typical_mistakes_get_their_hint(check, right, hints, capsys):
    check(right)
    check(right + 0.0004)  # rounds to the same 3 decimals
    assert "passed" in capsys.readouterr().out
    for wrong, words in hints.items():
        message = _fails(check, wrong)
        assert words in message, (wrong, message)
        assert_hint_hides(message, right, allowed=[0.1, 0.9, 1.0, 0.0, 0.2, 3, 4])


@pytest.mark.parametrize("check, right", [(c, r) for c, r, _ in HAND], ids=["G", "V_B", "V_A"])
def test_no_hand_check_message_reveals_the_answer(check, right):
    for wrong in np.round(np.linspace(-1.0, 2.0, 301), 3):
        if abs(wrong - right) < 5e-4:
            continue
        message = _fails(check, float(wrong))
        assert_hint_hides(message, right, allowed=[0.1, 0.9, 1.0, 0.0, 0.2, 3, 4, 0, 1, 2, wrong])


@pytest.mark.parametrize("check", [ch03.check_hand_return, ch05.check_hand_VB, ch05.check_hand_VA])
def test_hand_checks_raise_not_implemented_on_none_and_reject_non_numbers(check):
    with pytest.raises(NotImplementedError):
        check(None)
    assert "single number" in _fails(check, "0.458")
    assert "single number" in _fails(check, [0.458])


def _hidden_accepts(stem, grade_id, name, value) -> bool:
    """Whether the hidden tests of grade cell ``grade_id`` pass with ``name = value``."""
    cell = notebook.find(notebook.load(course.SOURCE / f"{stem}.ipynb"), grade_id)
    try:
        exec("\n".join(notebook.region_lines(cell.source, notebook.HIDDEN)), {name: value})  # noqa: S102
    except AssertionError:
        return False
    return True


def _self_check_accepts(check, value) -> bool:
    try:
        check(value)
    except CheckFailed:
        return False
    return True


@pytest.mark.parametrize("value", [0.458, 0.4584, 0.45849, 0.4585, 0.4575, 0.45749, 0.4576, 0.459, 0.457,
                                   0.46, np.float64(0.458), "0.458", True, [0.458]])
def test_hand_return_self_check_and_hidden_test_accept_the_same_answers(value, capsys):
    """Exercise 3.1: the hidden test rounds to 3 decimals like the self-check (0.4575, which rounds
    to 0.457, and the string "0.458" used to pass the hidden test's ±0.00051 window on float())."""
    assert _hidden_accepts("03_return", "test-return-hand", "G_by_hand", value) == \
        _self_check_accepts(ch03.check_hand_return, value)


# --------------------------------------------------------------------------- chapter questions

QUIZZES = [(ch03.check_quiz, "c"), (ch04.check_quiz, "b"), (ch05.check_quiz, "d")]


@pytest.mark.parametrize("check, right", QUIZZES, ids=["ch3", "ch4", "ch5"])
def test_quiz_explains_once_right_and_hints_without_naming_the_answer(check, right, capsys):
    check(right)
    check(f" ({right.upper()}) ")
    out = capsys.readouterr().out
    assert "passed" in out and len(out) > 60, "the explanation is shown after a right answer"
    for wrong in "abcd".replace(right, ""):
        message = _fails(check, wrong)
        assert f"{right})" not in message and f"'{right}'" not in message and f'"{right}"' not in message
        assert "passed" not in message
    assert "one letter" in _fails(check, "e")
    with pytest.raises(NotImplementedError):
        check(None)


def test_quiz_answers_are_stored_only_as_hashes():
    assert ch03._QUIZ == answer_hash("c", salt="Chapter 3 question")
    assert ch04._QUIZ == answer_hash("b", salt="Chapter 4 question")
    assert ch05._QUIZ == answer_hash("d", salt="Chapter 5 question")


# --------------------------------------------------------------------------- exercise 3.2

def _G(rewards, gamma):
    return sum(gamma ** t * r for t, r in enumerate(rewards))


def good_return(rewards, gamma):
    return float(_G(list(rewards), gamma))


WRONG_RETURNS = {
    "factor of γ": lambda r, g: sum(g ** (t + 1) * x for t, x in enumerate(r)),
    "reverse": lambda r, g: _G(list(r)[::-1], g),
    "without discounting": lambda r, g: float(sum(r)),
    "γ·t": lambda r, g: sum(g * t * x for t, x in enumerate(r)),
    "Only the last reward": lambda r, g: sum(list(r)[:-1]) + g ** (len(r) - 1) * list(r)[-1] if len(r) else 0.0,
    "first reward r_0 is missing": lambda r, g: _G(list(r), g) - (r[0] if len(r) else 0.0),
    "stop one step early": lambda r, g: _G(list(r)[:-1], g),
    "count the exponents down": lambda r, g: sum(g ** (len(r) - 1 - t) * x for t, x in enumerate(r)),
    "returned a list": lambda r, g: [g ** t * x for t, x in enumerate(r)],
    "forget the `return`": lambda r, g: None,
    "empty sum is zero": lambda r, g: _G(list(r), g) if len(r) else 1.0,
    "raised IndexError": lambda r, g: r[0] + _G(list(r)[1:], g) * g,
    "calls lecture5's own code": lambda r, g: l5.discounted_return(r, g),
    "wrong sign": lambda r, g: -_G(list(r), g),
}


def test_return_check_passes_a_correct_function_given_lists_or_arrays(capsys):
    ch03.check_return_function(good_return)
    ch03.check_return_function(lambda r, g: float(np.sum(g ** np.arange(len(r)) * np.asarray(r, float))))
    assert "passed" in capsys.readouterr().out


@pytest.mark.parametrize("words", list(WRONG_RETURNS))
def test_return_check_names_the_mistake_and_hides_the_values(words):
    message = _fails(ch03.check_return_function, WRONG_RETURNS[words])
    assert words in message, message
    expected = [_G(r, g) for r, g in ch03._CASES]
    inputs = [x for r, g in ch03._CASES for x in r + [g]] + [0.9, 1.0, 2.0, 3.0, 0.5]
    assert_hint_hides(message, *expected, allowed=inputs + [0, 1])


def test_return_check_raises_not_implemented_for_the_stub():
    def stub(rewards, gamma):
        raise NotImplementedError()

    with pytest.raises(NotImplementedError):
        ch03.check_return_function(stub)


def test_library_calls_sees_through_wrappers_and_ignores_allowed_names():
    def wrapper(r, g):
        return l5.Trajectory(np.zeros(len(r) + 1, int), np.zeros(len(r), int), np.asarray(r)).discounted_return(g)

    result, calls = library_calls(wrapper, [1.0, 2.0], 0.5)
    assert result == 2.0 and "lecture5.returns.discounted_return" in calls
    _, calls = library_calls(good_return, [1.0, 2.0], 0.5)
    assert calls == []
    _, calls = library_calls(lambda: l5.hallway(3), modules=("lecture5.evaluation",))
    assert calls == []


# --------------------------------------------------------------------------- exercise 4.1

def good_mc(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    total = 0.0
    for _ in range(n_episodes):
        total += l5.discounted_return(l5.rollout(mdp, policy, start, horizon, rng).rewards, gamma)
    return total / n_episodes


def _own_sampling_mc(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    total = 0.0
    for _ in range(n_episodes):
        s, G, w = start, 0.0, 1.0
        for _ in range(horizon):
            if mdp.terminal[s]:
                break
            a = rng.choice(mdp.n_actions, p=policy[s])
            G += w * mdp.R[s, a]
            w *= gamma
            s = rng.choice(mdp.n_states, p=mdp.P[s, a])
        total += G
    return total / n_episodes


def _no_reset(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    total, G = 0.0, 0.0
    for _ in range(n_episodes):
        G += l5.discounted_return(l5.rollout(mdp, policy, start, horizon, rng).rewards, gamma)
        total += G
    return total / n_episodes


WRONG_MC = {
    "undiscounted": lambda m, p, s, g, n, rng, horizon=200: good_mc(m, p, s, 1.0, n, rng, horizon),
    "*first* reward only": lambda m, p, s, g, n, rng, horizon=200: float(np.mean(
        [l5.rollout(m, p, s, horizon, rng).rewards[0] for _ in range(n)])),
    "'always step right'": lambda m, p, s, g, n, rng, horizon=200: good_mc(m, l5.toward_dock(m), s, g, n, rng),
    "reset the return": _no_reset,
    "rng": lambda m, p, s, g, n, rng, horizon=200: good_mc(m, p, s, g, n, np.random.default_rng()),
    "does not change with the random seed": lambda m, p, s, g, n, rng, horizon=200: float(
        l5.evaluate_exact(m, p, g)[s]),
    "calls lecture5.evaluation": lambda m, p, s, g, n, rng, horizon=200: float(
        l5.policy_evaluation(m, p, g)[s] + 1e-3 * rng.standard_normal()),
    "return one number": lambda m, p, s, g, n, rng, horizon=200: [good_mc(m, p, s, g, n, rng)],
}


def test_mc_check_passes_rollout_and_hand_sampling(capsys):
    ch04.check_mc_value(good_mc)
    ch04.check_mc_value(_own_sampling_mc)
    assert capsys.readouterr().out.count("passed") == 2


@pytest.mark.parametrize("words", list(WRONG_MC))
def test_mc_check_names_the_mistake_and_hides_the_exact_value(words):
    message = _fails(ch04.check_mc_value, WRONG_MC[words])
    assert words in message, message
    mdp = l5.hallway()
    exact = l5.evaluate_exact(mdp, l5.mdp.lean_toward_dock(mdp, 0.8), 0.9).tolist() + \
        l5.evaluate_exact(mdp, l5.mdp.lean_toward_dock(mdp, 0.8), 0.8).tolist()
    assert_hint_hides(message, *[v for v in exact if v != 0.0], allowed=[0.9, 0.8, 1, 4, 5, 0])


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
    message = _fails(ch05.check_backup, WRONG_BACKUPS[words])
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
    message = _fails(ch05.check_policy_evaluation, WRONG_EVALUATIONS[words])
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

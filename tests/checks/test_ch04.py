"""Self-checks of chapter 4 (values), ``lecture5.checks.ch04``: right answers pass, typical mistakes get their own hint,
and no failure message ever contains the expected value."""

from __future__ import annotations

import numpy as np
import pytest

import lecture5 as l5
from lecture5.checks import answer_hash, ch04
from tests.checks.hints import assert_hint_hides, failure


# --------------------------------------------------------------------------- chapter questions

QUIZZES = [(ch04.check_quiz, "b")]


@pytest.mark.parametrize("check, right", QUIZZES, ids=["ch4"])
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
    assert ch04._QUIZ == answer_hash("b", salt="Chapter 4 question")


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
    message = failure(ch04.check_mc_value, WRONG_MC[words])
    assert words in message, message
    mdp = l5.hallway()
    exact = l5.evaluate_exact(mdp, l5.mdp.lean_toward_dock(mdp, 0.8), 0.9).tolist() + \
        l5.evaluate_exact(mdp, l5.mdp.lean_toward_dock(mdp, 0.8), 0.8).tolist()
    assert_hint_hides(message, *[v for v in exact if v != 0.0], allowed=[0.9, 0.8, 1, 4, 5, 0])

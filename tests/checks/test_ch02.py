"""Self-checks of chapter 2 (policies and trajectories), ``lecture5.checks.ch02``: right answers pass, each plausible mistake gets its own hint,
and no failure message ever contains the expected answer."""

from __future__ import annotations

import numpy as np
import pytest

import lecture5 as l5
from lecture5.checks import ch02
from tests.checks.hints import failure


@pytest.mark.parametrize("check, right", [(ch02.check_quiz, "c")], ids=["ch2"])
def test_quizzes_explain_right_and_hint_wrong(check, right, capsys):
    check(right.upper())
    assert "passed" in capsys.readouterr().out
    hints = set()
    for letter in "abcd".replace(right, ""):
        message = failure(check, letter)
        assert f" {right}." not in message and f"({right})" not in message
        hints.add(message)
    assert len(hints) == 3, "each wrong letter deserves its own hint"


# ---------------------------------------------------------------- chapter 2

def test_policy_08(capsys):
    right = l5.mdp.lean_toward_dock(l5.hallway())
    ch02.check_policy_08(right)
    assert "passed" in capsys.readouterr().out
    assert "swapped" in failure(ch02.check_policy_08, right[:, ::-1])
    dock_like = right.copy()
    dock_like[5] = [0.2, 0.0, 0.8]
    assert "dock" in failure(ch02.check_policy_08, dock_like)
    assert "transposed" in failure(ch02.check_policy_08, right.T)
    stays = right.copy()
    stays[:5] = [0.2, 0.8, 0.0]
    message = failure(ch02.check_policy_08, stays)
    assert "never stays" in message


def _sampler(first=True, stop=True, short=0, argmax=False, global_rng=False):
    def sample_trajectory(mdp, policy, start, horizon, rng):
        s = start
        states = [s] if first else []
        for _ in range(horizon - short):
            if stop and mdp.terminal[s]:
                break
            if argmax:
                a = int(np.argmax(policy[s]))
            elif global_rng:
                a = np.random.choice(mdp.n_actions, p=policy[s])
            else:
                a = rng.choice(mdp.n_actions, p=policy[s])
            s = int(rng.choice(mdp.n_states, p=mdp.P[s, a]))
            states.append(s)
        return states
    return sample_trajectory


def test_sample_trajectory_passes(capsys):
    ch02.check_sample_trajectory(_sampler())
    assert "passed" in capsys.readouterr().out


@pytest.mark.parametrize("wrong, hint", [
    (_sampler(first=False), "start state s_0 is missing"),
    (_sampler(stop=False), "stop once it reaches the dock"),
    (_sampler(short=1), "one step too few"),
    (_sampler(argmax=True), "not always the most likely one"),
    (_sampler(global_rng=True), "same seed gave different"),
    (lambda m, p, s, h, r: l5.rollout(m, p, s, h, r).states.tolist(), "calls lecture5's own code"),
    (lambda m, p, s, h, r: _sampler()(m, p[:, ::-1], s, h, r), "action order"),
])
def test_sample_trajectory_names_the_mistake(wrong, hint):
    assert hint in failure(ch02.check_sample_trajectory, wrong)


def test_reach_estimate_tolerance_and_hints(capsys):
    mdp = l5.hallway()
    exact = l5.evaluation.reach_probability(mdp, l5.mdp.lean_toward_dock(mdp), 3, 4)
    ch02.check_reach_estimate(round(exact * 2000) / 2000 + 0.01)
    assert "passed" in capsys.readouterr().out
    for value, hint in [(0.64, "one step fewer"), (0.05, "swapped"), (exact, "fraction of your 2000"),
                        (0.7, "too far"), (1.2, "between 0 and 1")]:
        message = failure(ch02.check_reach_estimate, value)
        assert hint in message
        assert f"{exact:.4f}" not in message and f"{exact:.3f}" not in message


def test_exact_reach_probability_matches_the_hand_count():
    """From tile 3, within 4 steps: RR, or RLRR / LRRR — 0.8² + 2 · 0.2 · 0.8³."""
    mdp = l5.hallway()
    pi = l5.mdp.lean_toward_dock(mdp)
    assert l5.evaluation.reach_probability(mdp, pi, 3, 4) == pytest.approx(0.8 ** 2 + 2 * 0.2 * 0.8 ** 3)
    runs = [l5.rollout(mdp, pi, 3, 4, np.random.default_rng(k)) for k in range(4000)]
    share = np.mean([r.states[-1] == 5 for r in runs])
    assert share == pytest.approx(0.8 ** 2 + 2 * 0.2 * 0.8 ** 3, abs=0.025)

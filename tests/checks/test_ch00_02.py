"""Self-checks of chapters 0-2: right answers pass, each plausible mistake gets its own hint,
and no failure message ever contains the expected answer."""

from __future__ import annotations

import numpy as np
import pytest

import lecture5 as l5
from lecture5.checks import CheckFailed, ch00, ch01, ch02
from tests.checks.hints import assert_hint_hides

BREAK_EVEN = 0.7129474400419801


def _fails(check, answer) -> str:
    with pytest.raises(CheckFailed) as info:
        check(answer)
    return str(info.value)


# ---------------------------------------------------------------- chapter 0

def _trip(rewards_of, power=lambda t: t):
    def trip_score(gamma, start=0):
        return sum(gamma ** power(t) * r for t, r in enumerate(rewards_of(start)))
    return trip_score


def _right(start):
    return [-0.1] * (4 - start) + [1.0]


def test_trip_score_passes_the_right_function(capsys):
    ch00.check_trip_score(_trip(_right))
    assert "passed" in capsys.readouterr().out


@pytest.mark.parametrize("wrong, hint", [
    (_trip(_right, power=lambda t: t + 1), "exponent start at 1"),
    (lambda g, start=0: sum(_right(start)), "does not change with γ"),
    (_trip(lambda s: _right(0)), "same from every start tile"),
    (_trip(lambda s: [-0.1] * (4 - s) + [0.9]), "costs nothing extra"),
    (_trip(lambda s: [-0.1] * (5 - s) + [1.0]), "one costly move too many"),
    (_trip(lambda s: [-0.1] * (3 - s) + [1.0]), "one costly move too few"),
    (lambda g, start=0: -_trip(_right)(g, start), "sign is flipped"),
    (lambda g, start=0: l5.returns.go_return(g, start), "calls lecture5's own code"),
    (lambda g, start=0: "high", "expected a single number"),
    (lambda g, start=0: 1 / 0, "ZeroDivisionError"),
])
def test_trip_score_names_the_mistake(wrong, hint):
    message = _fails(ch00.check_trip_score, wrong)
    assert hint in message
    assert_hint_hides(message, *(l5.returns.go_return(gamma, start) for gamma, start in ch00._CASES), allowed=[0.1])


def test_trip_score_blank_is_not_implemented():
    with pytest.raises(NotImplementedError):
        ch00.check_trip_score(None)


def test_break_even_passes_at_3_decimals(capsys):
    ch00.check_break_even(BREAK_EVEN)
    ch00.check_break_even(0.713)
    assert capsys.readouterr().out.count("passed") == 2


@pytest.mark.parametrize("value, hint", [
    (0.806, "one more costly move"), (0.576, "from tile 1"), (0.7, "too coarse"),
    (0.72, "too coarse"), (0.712, "lies higher"), (0.714, "lies lower"), (0.3, "lies higher"),
    (1.5, "between 0 and 1"),
])
def test_break_even_hints_never_reveal_it(value, hint):
    message = _fails(ch00.check_break_even, value)
    assert hint in message
    assert_hint_hides(message, BREAK_EVEN, tol=1e-3, allowed=[value])   # not even the bracket 0.712–0.713


def test_the_prediction_explains_without_giving_away_exercise_0_2(capsys):
    """Its explanation (shown once the prediction is right) and hints name no break-even of tile 0."""
    texts = []
    for letter in "abcd":
        ch00.check_prediction(letter)
        texts.append(capsys.readouterr().out)
    for text in texts:
        assert_hint_hides(text, BREAK_EVEN)
    assert "0.1" in texts[0], "the explanation derives the break-even from tile 3"


def test_no_public_function_gives_the_break_even():
    names = [n for n in dir(l5.returns) + dir(l5) if "break" in n.lower() or "root" in n.lower()]
    assert not names


@pytest.mark.parametrize("check, right", [(ch00.check_quiz, "b"), (ch01.check_quiz, "d"), (ch02.check_quiz, "c")],
                         ids=["ch0", "ch1", "ch2"])
def test_quizzes_explain_right_and_hint_wrong(check, right, capsys):
    check(right.upper())
    assert "passed" in capsys.readouterr().out
    hints = set()
    for letter in "abcd".replace(right, ""):
        message = _fails(check, letter)
        assert f" {right}." not in message and f"({right})" not in message
        hints.add(message)
    assert len(hints) == 3, "each wrong letter deserves its own hint"


# ---------------------------------------------------------------- chapter 1

def _arrays(n, swap=False, wall=True, absorbing=True, arrive=1.0, stay=0.0, wall_cost=-0.1, size=None):
    n = size or n
    dock = n - 1
    P, R = np.zeros((n, 3, n)), np.zeros((n, 3))
    lo, hi = (2, 0) if swap else (0, 2)
    for s in range(dock):
        if wall or s > 0:
            P[s, lo, max(s - 1, 0)] = 1.0
        P[s, 1, s] = 1.0
        P[s, hi, s + 1] = 1.0
        R[s, lo] = wall_cost if s == 0 else -0.1
        R[s, 1] = stay
        R[s, hi] = arrive if s + 1 == dock else -0.1
    if absorbing:
        P[dock, :, dock] = 1.0
    return P, R


def test_hallway_arrays_pass(capsys):
    ch01.check_hallway_arrays(_arrays)
    assert "passed" in capsys.readouterr().out


@pytest.mark.parametrize("wrong, hint", [
    (lambda n: _arrays(n, swap=True), "left and right are swapped"),
    (lambda n: _arrays(n, wall=False), "bumps the wall"),
    (lambda n: _arrays(n, absorbing=False), "dock is absorbing"),
    (lambda n: _arrays(n, arrive=-0.1), "arrives at the dock"),
    (lambda n: _arrays(n, arrive=0.9), "arrives at the dock"),
    (lambda n: _arrays(n, stay=-0.1), "staying put costs nothing"),
    (lambda n: _arrays(n, wall_cost=0.0), "still a move"),
    (lambda n: _arrays(n, size=4), "4-tile arrays are right"),
    (lambda n: (_arrays(n)[0].transpose(0, 2, 1), _arrays(n)[1]), "wrong order"),
    (lambda n: (_arrays(n)[0], _arrays(n)[1].T), "transposed"),
    (lambda n: (l5.hallway(n).P, l5.hallway(n).R), "calls lecture5's own code"),
    (lambda n: _arrays(n)[0], "the pair (P, R)"),
])
def test_hallway_arrays_name_the_mistake_without_the_arrays(wrong, hint):
    message = _fails(ch01.check_hallway_arrays, wrong)
    assert hint in message
    ref = l5.hallway(4)
    assert str(ref.P) not in message and str(ref.R) not in message
    assert "[" not in message.replace("P[", "").replace("R[", ""), "a hint prints an array"


def test_row_sums_are_diagnosed_with_a_dock_row():
    P, R = _arrays(4)
    P[1, 2] = 0.5
    assert "must sum to 1" in ch01.diagnose_hallway_arrays(P, R, 4)
    assert ch01.diagnose_hallway_arrays(*_arrays(5), n_tiles=5) is None


# ---------------------------------------------------------------- chapter 2

def test_policy_08(capsys):
    right = l5.mdp.lean_toward_dock(l5.hallway())
    ch02.check_policy_08(right)
    assert "passed" in capsys.readouterr().out
    assert "swapped" in _fails(ch02.check_policy_08, right[:, ::-1])
    dock_like = right.copy()
    dock_like[5] = [0.2, 0.0, 0.8]
    assert "dock" in _fails(ch02.check_policy_08, dock_like)
    assert "transposed" in _fails(ch02.check_policy_08, right.T)
    stays = right.copy()
    stays[:5] = [0.2, 0.8, 0.0]
    message = _fails(ch02.check_policy_08, stays)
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
    assert hint in _fails(ch02.check_sample_trajectory, wrong)


def test_reach_estimate_tolerance_and_hints(capsys):
    mdp = l5.hallway()
    exact = l5.evaluation.reach_probability(mdp, l5.mdp.lean_toward_dock(mdp), 3, 4)
    ch02.check_reach_estimate(round(exact * 2000) / 2000 + 0.01)
    assert "passed" in capsys.readouterr().out
    for value, hint in [(0.64, "one step fewer"), (0.05, "swapped"), (exact, "fraction of your 2000"),
                        (0.7, "too far"), (1.2, "between 0 and 1")]:
        message = _fails(ch02.check_reach_estimate, value)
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


def test_trip_domain_break_even_bracket():
    """The trip loses just below the break-even and pays just above it (cross-check of the hash)."""
    assert l5.returns.go_return(BREAK_EVEN - 1e-6) < 0 < l5.returns.go_return(BREAK_EVEN + 1e-6)
    assert l5.returns.compare_trip(BREAK_EVEN - 1e-3).verdict == "stay"
    assert l5.returns.compare_trip(BREAK_EVEN + 1e-3).verdict == "go"
    g = np.linspace(0, 1, 101)
    assert l5.returns.go_return_curve(g) == pytest.approx([l5.returns.go_return(x) for x in g])
    with pytest.raises(ValueError, match=r"start \(a tile before the dock\) must be a state index"):
        l5.returns.trip_rewards(start=5)

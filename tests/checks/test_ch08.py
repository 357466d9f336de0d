"""Self-checks of chapter 8 (the cliff's cost), ``lecture5.checks.ch08``: the self-checks hint without revealing, and the hidden tests catch every wrong answer.

The second half runs, in-process and fast, the hidden-test part of every grade
cell of the master: against the master's answers (all must pass) and
against each wrong answer in ``tests/wrong_answers/`` (the hidden tests of the
replaced answer's grade cell must fail) — the tests TAs grade on, without the
self-check in front of them."""

from __future__ import annotations

import numpy as np
import pytest

from tests import course_grading as CG
from tests.checks.hints import assert_hint_hides
from tests.checks.inprocess import hidden_failures as _run
import lecture5 as l5
from lecture5.checks import CheckFailed, answer_hash, ch08

# --------------------------------------------------------------------------- Monte Carlo variants

_GOOD = {
    "vectorized": '''
def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    lost = np.zeros(n_episodes, dtype=bool)
    cost = np.zeros(n_episodes)
    for t in range(1, horizon + 1):
        lost |= rng.random(n_episodes) < epsilon
        cost += lost
    return float(cost.mean()), float(cost.std(ddof=1) / np.sqrt(n_episodes))
''',
    "geometric": '''
def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    if epsilon == 0:
        return 0.0, 0.0
    first = rng.geometric(epsilon, size=n_episodes)
    cost = np.clip(horizon - first + 1, 0, None).astype(float)
    return cost.mean(), cost.std() / np.sqrt(n_episodes)
''',
    "loops": '''
def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    costs = []
    for _ in range(n_episodes):
        lost, cost = False, 0
        for t in range(1, horizon + 1):
            if not lost and rng.random() < epsilon:
                lost = True
            cost += lost
        costs.append(cost)
    costs = np.array(costs, dtype=float)
    return costs.mean(), costs.std(ddof=1) / np.sqrt(n_episodes)
''',
}


def _define(src, name):
    ns = {"np": np, "l5": l5}
    exec(src, ns)
    return ns[name]


def _message(excinfo):
    return str(excinfo.value)


@pytest.mark.parametrize("kind", sorted(_GOOD))
def test_correct_monte_carlo_passes(kind, capsys):
    ch08.check_mc_cliff_cost(_define(_GOOD[kind], "mc_cliff_cost"))
    assert "passed" in capsys.readouterr().out


_EXPECTED_HINT = {
    "mc-naive-eps-H": "naive",
    "mc-never-resets-lost": "reset",
    "mc-cost-only-at-slip": "only for the step",
    "mc-off-by-one-steps": "off by one",
    "mc-charges-before-slipping": "off by one",
    "mc-sem-is-std": "divided by √n",
    "mc-sem-over-n": "not by n",
    "mc-own-fixed-seed": "different seeds",
    "mc-calls-simulate": "lecture5's own code",
    "mc-calls-closed-form": "lecture5's own code",
    "mc-runs-library-code-as-its-own": "lecture5's own code",
}


@pytest.mark.parametrize("label", sorted(_EXPECTED_HINT))
def test_each_monte_carlo_mistake_gets_its_own_hint(label):
    func = _define(CG.wrong_answers("08_cliff_cost")[label]["ex-mc-cliff"], "mc_cliff_cost")
    with pytest.raises(CheckFailed) as excinfo:
        ch08.check_mc_cliff_cost(func)
    msg = _message(excinfo)
    assert _EXPECTED_HINT[label] in msg, msg
    assert_hint_hides(msg, *(l5.expected_cliff_cost(e, h) for e, h, _, _ in ch08._CASES))


def test_monte_carlo_check_reports_shape_and_crash_problems():
    with pytest.raises(CheckFailed, match="pair"):
        ch08.check_mc_cliff_cost(lambda e, h, n, rng: 1.0)
    with pytest.raises(CheckFailed, match="return"):
        ch08.check_mc_cliff_cost(lambda e, h, n, rng: None)
    with pytest.raises(CheckFailed, match="ZeroDivisionError"):
        ch08.check_mc_cliff_cost(lambda e, h, n, rng: (1 / 0, 0))


def test_monte_carlo_check_on_the_stub_raises_not_implemented():
    def stub(epsilon, horizon, n_episodes, rng):
        raise NotImplementedError()
    with pytest.raises(NotImplementedError):
        ch08.check_mc_cliff_cost(stub)
    with pytest.raises(NotImplementedError):
        ch08.check_mc_cliff_cost(None)


def test_edge_cases_are_checked():
    base = _define(_GOOD["vectorized"], "mc_cliff_cost")

    def bad_at_eps_one(epsilon, horizon, n, rng):
        mean, sem = base(epsilon, horizon, n, rng)
        return (mean - 1, sem) if epsilon == 1.0 else (mean, sem)
    with pytest.raises(CheckFailed, match="ε = 1.0"):
        ch08.check_mc_cliff_cost(bad_at_eps_one)


# --------------------------------------------------------------------------- the lab

_H = [5, 10, 20, 35, 50, 75, 100, 150, 200, 300, 500, 1000, 2000]


def _lab(mc):
    rng = np.random.default_rng(8)
    pairs = [mc(0.02, h, 1000, rng) for h in _H]
    return np.array([m for m, _ in pairs]), np.array([s for _, s in pairs])


def test_lab_check_passes_a_real_measurement(capsys):
    means, sems = _lab(_define(_GOOD["vectorized"], "mc_cliff_cost"))
    ch08.check_lab(_H, means, sems, 0.02, 1000)
    assert "passed" in capsys.readouterr().out


def test_lab_check_rejects_predictions_posing_as_measurements():
    means, sems = _lab(_define(_GOOD["vectorized"], "mc_cliff_cost"))
    H = np.array(_H, float)
    with pytest.raises(CheckFailed, match="naive"):
        ch08.check_lab(_H, 0.02 * H, sems, 0.02, 1000)
    with pytest.raises(CheckFailed, match="bound"):
        ch08.check_lab(_H, 0.02 * H ** 2, sems, 0.02, 1000)
    with pytest.raises(CheckFailed, match="standard deviation"):
        ch08.check_lab(_H, means, sems * np.sqrt(1000), 0.02, 1000)
    exact = l5.expected_cliff_cost(0.02, H)
    with pytest.raises(CheckFailed, match="closed form"):
        ch08.check_lab(_H, exact, sems, 0.02, 1000)
    with pytest.raises(CheckFailed, match="one mean and one sem per horizon"):
        ch08.check_lab(_H, means[:3], sems[:3], 0.02, 1000)
    with pytest.raises(NotImplementedError):
        ch08.check_lab(_H, None, None, 0.02, 1000)


# --------------------------------------------------------------------------- ratio and questions

def test_prediction_explains_every_option_without_naming_the_right_one(capsys):
    ch08.check_prediction(" C ")
    assert "16" in capsys.readouterr().out
    for letter in "abd":
        ch08.check_prediction(letter)   # graded for commitment: it passes
        out = capsys.readouterr().out
        assert "disagree" in out and "(c)" not in out and " c)" not in out


def test_step_argument_hints_without_naming_the_union_bound():
    ch08.check_step_argument("c")
    for letter in "abd":
        with pytest.raises(CheckFailed) as excinfo:
            ch08.check_step_argument(letter)
        assert "union" not in _message(excinfo)
    with pytest.raises(NotImplementedError):
        ch08.check_step_argument(None)


def test_summed_bound_check_accepts_any_correct_form_and_names_the_slips(capsys):
    for good in (lambda e, h: e * h * (h + 1) / 2, lambda e, h: sum(e * t for t in range(1, h + 1)),
                 lambda e, h: np.float64(e) * np.arange(1, h + 1).sum()):
        ch08.check_summed_bound(good)
    assert "passed" in capsys.readouterr().out
    for wrong, word in ((lambda e, h: e * h * h, "ε·H²,"), (lambda e, h: e * h * h / 2, "H²/2"),
                        (lambda e, h: e * h * (h - 1) / 2, "one step"), (lambda e, h: e * h, "ε·H,"),
                        (lambda e, h: sum(1 - (1 - e) ** t for t in range(1, h + 1)), "exact")):
        with pytest.raises(CheckFailed) as excinfo:
            ch08.check_summed_bound(wrong)
        assert word in _message(excinfo), _message(excinfo)
        assert_hint_hides(_message(excinfo), *(ch08._summed(e, h) for e, h in ch08._SUM_CASES))
    with pytest.raises(CheckFailed) as excinfo:
        ch08.check_summed_bound(lambda e, h: l5.compounding.union_bound(e, h))
    assert "lecture5" in _message(excinfo)


def test_chapter_question_explains_once_right_and_hints_otherwise(capsys):
    ch08.check_question(" D ")
    assert "halfway" in capsys.readouterr().out
    for letter in "abc":
        with pytest.raises(CheckFailed) as excinfo:
            ch08.check_question(letter)
        assert "halfway" not in _message(excinfo) and "= 5" not in _message(excinfo)


def test_hashes_in_the_checks_are_of_the_right_answers():
    assert answer_hash("c", salt="Prediction 8") == ch08._PREDICTION
    assert answer_hash("c", salt="Exercise 8.3a") == ch08._STEP
    assert answer_hash("d", salt="Chapter 8 question") == ch08._QUESTION


# --------------------------------------------------------------------------- hidden tests, in process


@pytest.mark.parametrize("stem", ["08_cliff_cost"])
def test_hidden_tests_pass_on_the_master(stem):
    assert _run(stem, {}) == set()


@pytest.mark.parametrize("stem,label", [(s, label) for s in ("08_cliff_cost",)
                                        for label in sorted(CG.wrong_answers(s))])
def test_hidden_tests_catch_each_wrong_answer(stem, label):
    replacements = CG.wrong_answers(stem)[label]
    failed = _run(stem, replacements)
    assert set(replacements) <= failed, f"hidden tests pass the wrong answer {label}"


def test_hidden_tests_pass_other_correct_implementations():
    for kind in ("geometric", "loops"):
        assert _run("08_cliff_cost", {"ex-mc-cliff": _GOOD[kind]}) == set(), kind

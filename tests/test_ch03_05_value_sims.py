"""Partial sums (lecture5.returns); Monte Carlo returns, their variance and the backup stepper (lecture5.evaluation).

Cross-checks one method against another: Monte Carlo against the exact solve,
the stepper against ``evaluation_sweeps``, the variance formula against sampling.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lecture5 as l5


@given(gamma=st.floats(0.0, 0.999), r_max=st.floats(0.01, 10.0), n=st.integers(1, 300))
@settings(max_examples=60, deadline=None)
def test_partial_sums_climb_but_stay_under_the_bound(gamma, r_max, n):
    sums = l5.returns.partial_sums(r_max, gamma, n)
    assert sums.shape == (n,)
    assert np.all(np.diff(sums) >= 0)
    assert sums[-1] <= l5.return_bound(r_max, gamma) * (1 + 1e-12)


def test_partial_sums_reach_the_bound_for_gamma_below_one_and_grow_for_gamma_one():
    assert l5.returns.partial_sums(1.0, 0.9, 400)[-1] == pytest.approx(10.0, abs=1e-12)
    np.testing.assert_allclose(l5.returns.partial_sums(2.0, 1.0, 5), [2, 4, 6, 8, 10])
    with pytest.raises(ValueError):
        l5.returns.partial_sums(1.0, 1.5, 3)


def test_lean_toward_dock_is_a_policy_and_its_ends_are_the_simple_policies():
    mdp = l5.hallway(6)
    policy = l5.mdp.lean_toward_dock(mdp, 0.7)
    np.testing.assert_allclose(l5.check_policy(mdp, policy).sum(axis=1), 1.0)
    np.testing.assert_array_equal(l5.mdp.lean_toward_dock(mdp, 1.0)[:5], l5.toward_dock(mdp)[:5])
    assert l5.mdp.lean_toward_dock(mdp, 0.0)[:5, l5.LEFT].tolist() == [1.0] * 5
    assert l5.mdp.lean_toward_dock(mdp, 0.7)[5].tolist() == [0.0, 1.0, 0.0]   # the dock: stay
    with pytest.raises(ValueError):
        l5.mdp.lean_toward_dock(mdp, 1.2)


@pytest.mark.parametrize("p_right, start, gamma", [(0.8, 0, 0.9), (0.6, 3, 0.5), (0.9, 2, 0.99)])
def test_monte_carlo_mean_agrees_with_the_exact_value(p_right, start, gamma):
    mdp = l5.hallway(6)
    policy = l5.mdp.lean_toward_dock(mdp, p_right)
    returns = l5.evaluation.mc_returns(mdp, policy, start, gamma, 3000, np.random.default_rng(1))
    exact = l5.evaluate_exact(mdp, policy, gamma)[start]
    se = np.sqrt(l5.evaluation.return_variance(mdp, policy, gamma)[start] / returns.size)
    assert abs(returns.mean() - exact) < 5 * se


def test_return_variance_matches_the_spread_of_sampled_returns():
    mdp = l5.hallway(6)
    policy = l5.mdp.lean_toward_dock(mdp, 0.8)
    returns = l5.evaluation.mc_returns(mdp, policy, 1, 0.9, 6000, np.random.default_rng(2))
    sd = np.sqrt(l5.evaluation.return_variance(mdp, policy, 0.9)[1])
    assert returns.std(ddof=1) == pytest.approx(sd, rel=0.05)


def test_return_variance_of_a_coin_flip_chain():
    # from state 0: reward 1 and stop (p = 0.5) or reward 0 and stop; G is Bernoulli(0.5)
    mdp = l5.TabularMDP(P=[[[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [[0, 1, 0], [0, 1, 0]], [[0, 0, 1], [0, 0, 1]]],
                        R=[[1.0, 0.0], [0.0, 0.0], [0.0, 0.0]], terminal=[False, True, True])
    policy = [[0.5, 0.5], [1.0, 0.0], [1.0, 0.0]]
    np.testing.assert_allclose(l5.evaluation.return_variance(mdp, policy, 0.9), [0.25, 0.0, 0.0])


def test_deterministic_policy_has_zero_variance_and_constant_samples():
    mdp = l5.hallway(6)
    policy = l5.toward_dock(mdp)
    np.testing.assert_allclose(l5.evaluation.return_variance(mdp, policy, 0.9), 0.0, atol=1e-12)
    returns = l5.evaluation.mc_returns(mdp, policy, 0, 0.9, 5, np.random.default_rng(0))
    np.testing.assert_allclose(returns, l5.discounted_return([-0.1] * 4 + [1.0], 0.9))


def test_mc_returns_is_reproducible_with_a_seed():
    mdp = l5.hallway(6)
    policy = l5.mdp.lean_toward_dock(mdp)
    a = l5.evaluation.mc_returns(mdp, policy, 0, 0.9, 50, np.random.default_rng(5))
    b = l5.evaluation.mc_returns(mdp, policy, 0, 0.9, 50, np.random.default_rng(5))
    c = l5.evaluation.mc_returns(mdp, policy, 0, 0.9, 50, np.random.default_rng(6))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_running_estimate_matches_numpy_on_every_prefix():
    x = np.random.default_rng(3).normal(size=40)
    mean, se = l5.evaluation.running_estimate(x)
    for k in (2, 10, 40):
        assert mean[k - 1] == pytest.approx(x[:k].mean())
        assert se[k - 1] == pytest.approx(x[:k].std(ddof=1) / np.sqrt(k))
    assert np.isnan(se[0])
    with pytest.raises(ValueError):
        l5.evaluation.running_estimate([])


def test_backup_stepper_follows_evaluation_sweeps_and_resets():
    mdp = l5.hallway(10)
    policy = l5.mdp.lean_toward_dock(mdp, 0.8)
    stepper = l5.evaluation.BackupStepper(mdp, policy, 0.9)
    history = l5.evaluation_sweeps(mdp, policy, 0.9, n_sweeps=12)
    for k in range(1, 13):
        stepper.step()
        np.testing.assert_allclose(stepper.V, history[k])
        np.testing.assert_allclose(stepper.change, np.abs(history[k] - history[k - 1]))
        assert stepper.sweeps == k
    stepper.reset()
    assert stepper.sweeps == 0 and not stepper.V.any() and stepper.max_change == 0.0
    for _ in range(300):
        stepper.step()
    assert stepper.max_error < 1e-10
    np.testing.assert_allclose(stepper.exact, l5.evaluate_exact(mdp, policy, 0.9))


def test_format_q_table_lists_live_states_and_actions():
    mdp = l5.hallway(6)
    V = l5.evaluate_exact(mdp, l5.toward_dock(mdp), 0.9)
    lines = l5.text.format_q_table(mdp, l5.q_values(mdp, V, 0.9)).splitlines()
    assert lines[0].split() == ["state", "left", "stay", "right"]
    assert len(lines) == 1 + 5 and not any("DOCK" in line for line in lines)
    assert lines[-1].split()[-1] == "1.000"
    with pytest.raises(ValueError):
        l5.text.format_q_table(mdp, np.zeros((2, 3)))

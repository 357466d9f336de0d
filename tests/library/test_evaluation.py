"""Policy evaluation: the lecture's numbers, Sutton & Barto Example 4.1, sweeps vs. the
exact solve, Q from V, the sweep history, and the γ = 1 termination check."""


import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from lecture5.evaluation import (bellman_backup, evaluate_exact, evaluation_sweeps, policy_evaluation,
                                 policy_reward, policy_transition, q_values)
from lecture5.mdp import LEFT, RIGHT, STAY, TabularMDP, hallway, stay_put, toward_dock
import lecture5 as l5

HALLWAY_V = [0.3122, 0.458, 0.62, 0.8, 1.0, 0.0]
BAD_GAMMAS = [-0.1, 1.5, np.nan, "0.9", True, None]


# --------------------------------------------------------------------------- the lecture's numbers

@pytest.mark.parametrize("evaluate", [policy_evaluation, evaluate_exact])
def test_three_tile_chain(evaluate):
    mdp = hallway(n_tiles=3)
    V = evaluate(mdp, toward_dock(mdp), 0.9)
    assert V[1] == pytest.approx(1.0, abs=1e-9)   # V(B)
    assert V[0] == pytest.approx(0.8, abs=1e-9)   # V(A)
    assert V[2] == 0.0                            # the dock


@pytest.mark.parametrize("evaluate", [policy_evaluation, evaluate_exact])
def test_six_tile_hallway(evaluate):
    mdp = hallway(n_tiles=6)
    np.testing.assert_allclose(evaluate(mdp, toward_dock(mdp), 0.9), HALLWAY_V, atol=1e-9)


def test_stay_put_is_worth_nothing_at_gamma_below_one():
    mdp = hallway(n_tiles=6)
    np.testing.assert_allclose(policy_evaluation(mdp, stay_put(mdp), 0.9), 0.0)


# --------------------------------------------------------------------------- Sutton & Barto Example 4.1

def gridworld_4x4():
    """Sutton & Barto Example 4.1: 4x4 grid, actions up/down/right/left, moves off the grid
    leave the state unchanged, reward -1 on every transition, terminal corners 0 and 15."""
    n = 4
    moves = [(-1, 0), (1, 0), (0, 1), (0, -1)]
    P = np.zeros((n * n, 4, n * n))
    for s in range(n * n):
        row, col = divmod(s, n)
        for a, (dr, dc) in enumerate(moves):
            r, c = row + dr, col + dc
            if not (0 <= r < n and 0 <= c < n):
                r, c = row, col
            P[s, a, r * n + c] = 1.0
    terminal = np.zeros(n * n, dtype=bool)
    terminal[[0, n * n - 1]] = True
    return TabularMDP(P, -np.ones((n * n, 4)), terminal=terminal)


SB_41_CONVERGED = np.array([
    [0, -14, -20, -22],
    [-14, -18, -20, -20],
    [-20, -20, -18, -14],
    [-22, -20, -14, 0],
], dtype=float)

# Figure 4.1, rounded to one decimal as printed in the book
SB_41_SWEEP = {
    1: [[0.0, -1.0, -1.0, -1.0], [-1.0, -1.0, -1.0, -1.0], [-1.0, -1.0, -1.0, -1.0], [-1.0, -1.0, -1.0, 0.0]],
    3: [[0.0, -2.4, -2.9, -3.0], [-2.4, -2.9, -3.0, -2.9], [-2.9, -3.0, -2.9, -2.4], [-3.0, -2.9, -2.4, 0.0]],
    10: [[0.0, -6.1, -8.4, -9.0], [-6.1, -7.7, -8.4, -8.4], [-8.4, -8.4, -7.7, -6.1], [-9.0, -8.4, -6.1, 0.0]],
}


@pytest.mark.parametrize("evaluate", [policy_evaluation, evaluate_exact])
def test_sutton_barto_example_4_1(evaluate):
    mdp = gridworld_4x4()
    V = evaluate(mdp, np.full((16, 4), 0.25), 1.0)
    np.testing.assert_allclose(V.reshape(4, 4), SB_41_CONVERGED, atol=1e-6)


def test_sutton_barto_figure_4_1_sweeps():
    history = evaluation_sweeps(gridworld_4x4(), np.full((16, 4), 0.25), 1.0, n_sweeps=10)
    for k, table in SB_41_SWEEP.items():
        np.testing.assert_allclose(history[k].reshape(4, 4), table, atol=0.05 + 1e-9)
    # k = 2 exactly: -1.75 next to a terminal corner, -2 elsewhere (the book truncates to -1.7)
    np.testing.assert_allclose(history[2].reshape(4, 4)[0], [0, -1.75, -2, -2])


# --------------------------------------------------------------------------- sweeps vs exact on random MDPs

@st.composite
def random_mdps(draw, max_states=6, max_actions=3, min_mass=0.0):
    n_states = draw(st.integers(1, max_states))
    n_actions = draw(st.integers(1, max_actions))
    weights = draw(hnp.arrays(float, (n_states, n_actions, n_states), elements=st.floats(min_mass, 1.0)))
    weights[..., 0] += 1e-3  # no all-zero row
    P = weights / weights.sum(axis=2, keepdims=True)
    R = draw(hnp.arrays(float, (n_states, n_actions), elements=st.floats(-5, 5)))
    terminal = draw(hnp.arrays(bool, n_states))
    raw = draw(hnp.arrays(float, (n_states, n_actions), elements=st.floats(0.0, 1.0)))
    raw[:, 0] += 1e-3
    policy = raw / raw.sum(axis=1, keepdims=True)
    return TabularMDP(P, R, terminal=terminal), policy


@settings(max_examples=50, deadline=None)
@given(case=random_mdps(), gamma=st.floats(0.0, 0.95))
def test_sweeps_agree_with_exact(case, gamma):
    mdp, policy = case
    V_iter = policy_evaluation(mdp, policy, gamma, tol=1e-12)
    V_exact = evaluate_exact(mdp, policy, gamma)
    np.testing.assert_allclose(V_iter, V_exact, atol=1e-8)
    np.testing.assert_array_equal(V_exact[mdp.terminal], 0.0)
    # the fixed point of the backup
    np.testing.assert_allclose(bellman_backup(mdp, policy, V_exact, gamma), V_exact, atol=1e-9)


@settings(max_examples=50, deadline=None)
@given(case=random_mdps(min_mass=0.05))
def test_gamma_one_either_raises_or_agrees(case):
    mdp, policy = case
    try:
        V_exact = evaluate_exact(mdp, policy, 1.0)
    except ValueError as err:
        assert "gamma = 1 needs a policy that reaches a terminal state" in str(err)
        with pytest.raises(ValueError, match="gamma = 1"):
            policy_evaluation(mdp, policy, 1.0)
        return
    np.testing.assert_allclose(policy_evaluation(mdp, policy, 1.0, tol=1e-12), V_exact, atol=1e-7)


def test_large_random_mdp_sweeps_agree_with_exact():
    rng = np.random.default_rng(0)
    n_states, n_actions = 200, 4
    P = rng.random((n_states, n_actions, n_states))
    P /= P.sum(axis=2, keepdims=True)
    mdp = TabularMDP(P, rng.normal(size=(n_states, n_actions)))
    policy = rng.dirichlet(np.ones(n_actions), size=n_states)
    np.testing.assert_allclose(policy_evaluation(mdp, policy, 0.9),
                               evaluate_exact(mdp, policy, 0.9), atol=1e-8)


# --------------------------------------------------------------------------- policy_reward / policy_transition

def test_policy_reward_and_transition():
    mdp = hallway(n_tiles=3)
    policy = np.array([[0.5, 0.25, 0.25]] * 3)
    # tile A: left bumps the wall (-0.1), stay (0), right (-0.1)
    np.testing.assert_allclose(policy_reward(mdp, policy), [-0.075, 0.5 * -0.1 + 0.25 * 1.0, 0.0])
    np.testing.assert_allclose(policy_transition(mdp, policy)[0], [0.75, 0.25, 0.0])
    np.testing.assert_allclose(policy_transition(mdp, policy).sum(axis=1), 1.0)


# --------------------------------------------------------------------------- q_values

def test_q_values_hallway_by_hand():
    mdp = hallway(n_tiles=3)
    Q = q_values(mdp, [0.8, 1.0, 0.0], 0.9)
    assert Q[0, RIGHT] == pytest.approx(-0.1 + 0.9 * 1.0)
    assert Q[0, LEFT] == pytest.approx(-0.1 + 0.9 * 0.8)     # wall bump
    assert Q[0, STAY] == pytest.approx(0.9 * 0.8)            # freeze: free, but no progress
    assert Q[1, RIGHT] == pytest.approx(1.0)
    np.testing.assert_array_equal(Q[2], 0.0)


@settings(max_examples=50, deadline=None)
@given(case=random_mdps(), gamma=st.floats(0.0, 0.95))
def test_q_values_average_to_v(case, gamma):
    mdp, policy = case
    V = evaluate_exact(mdp, policy, gamma)
    Q = q_values(mdp, V, gamma)
    np.testing.assert_allclose((policy * Q).sum(axis=1), V, atol=1e-9)


def test_q_values_rejects_bad_v():
    with pytest.raises(ValueError, match=r"V must have shape \(S,\) = \(3,\); got shape \(2,\)"):
        q_values(hallway(n_tiles=3), [0.0, 0.0], 0.9)


# --------------------------------------------------------------------------- bellman_backup and the history

def test_one_backup_from_zero_is_the_expected_reward():
    mdp = hallway(n_tiles=6)
    policy = toward_dock(mdp)
    np.testing.assert_allclose(bellman_backup(mdp, policy, np.zeros(6), 0.9), policy_reward(mdp, policy))


def test_backup_holds_terminal_at_zero():
    mdp = hallway(n_tiles=3)
    V = bellman_backup(mdp, toward_dock(mdp), [5.0, 5.0, 5.0], 0.9)
    np.testing.assert_allclose(V, [-0.1 + 4.5, 1.0 + 4.5, 0.0])


def test_history_carries_the_dock_back_one_tile_per_sweep():
    mdp = hallway(n_tiles=6)
    history = evaluation_sweeps(mdp, toward_dock(mdp), 0.9, n_sweeps=7)
    assert history.shape == (8, 6)
    np.testing.assert_array_equal(history[0], 0.0)
    for k in range(1, 8):
        # tiles within k steps of the dock already hold their final value ...
        reached = [s for s in range(5) if 5 - s <= k]
        np.testing.assert_allclose(history[k, reached], np.array(HALLWAY_V)[reached], atol=1e-12)
        # ... the others have only paid k discounted step costs so far
        not_reached = [s for s in range(5) if 5 - s > k]
        cost_so_far = -0.1 * sum(0.9 ** t for t in range(k))
        np.testing.assert_allclose(history[k, not_reached], cost_so_far, atol=1e-12)
        assert np.sum(history[k, :5] > 0) == min(k, 5)
        assert history[k, 5] == 0.0


def test_history_matches_policy_evaluation_history():
    mdp = hallway(n_tiles=6)
    V, history = policy_evaluation(mdp, toward_dock(mdp), 0.9, return_history=True)
    np.testing.assert_array_equal(history[-1], V)
    np.testing.assert_allclose(history, evaluation_sweeps(mdp, toward_dock(mdp), 0.9, len(history) - 1))
    # converged: the last change is below tol
    assert np.max(np.abs(history[-1] - history[-2])) < 1e-10


def test_history_zero_sweeps_and_start_values():
    mdp = hallway(n_tiles=3)
    policy = toward_dock(mdp)
    np.testing.assert_array_equal(evaluation_sweeps(mdp, policy, 0.9, 0), [[0.0, 0.0, 0.0]])
    np.testing.assert_array_equal(evaluation_sweeps(mdp, policy, 0.9, 0.0), [[0.0, 0.0, 0.0]])
    history = evaluation_sweeps(mdp, policy, 0.9, 1, V0=[2.0, 3.0, 4.0])
    np.testing.assert_allclose(history, [[2.0, 3.0, 0.0], [-0.1 + 2.7, 1.0, 0.0]])


@pytest.mark.parametrize("n_sweeps", [-1, 2.5, "3", None])
def test_history_rejects_bad_sweep_counts(n_sweeps):
    mdp = hallway(n_tiles=3)
    with pytest.raises(ValueError, match="n_sweeps must be a non-negative integer; got"):
        evaluation_sweeps(mdp, toward_dock(mdp), 0.9, n_sweeps)


def test_not_converged_raises_runtime_error():
    mdp = hallway(n_tiles=6)
    with pytest.raises(RuntimeError, match="did not converge within max_sweeps=3"):
        policy_evaluation(mdp, toward_dock(mdp), 0.9, max_sweeps=3)


@pytest.mark.parametrize("tol", [0, -1e-3, "small", None])
def test_bad_tol(tol):
    mdp = hallway(n_tiles=3)
    with pytest.raises(ValueError, match="tol must be a positive number"):
        policy_evaluation(mdp, toward_dock(mdp), 0.9, tol=tol)


# --------------------------------------------------------------------------- bad γ and bad policies everywhere

def evaluation_calls():
    mdp = hallway(n_tiles=3)
    policy = toward_dock(mdp)
    return {
        "bellman_backup": lambda g: bellman_backup(mdp, policy, np.zeros(3), g),
        "policy_evaluation": lambda g: policy_evaluation(mdp, policy, g),
        "evaluate_exact": lambda g: evaluate_exact(mdp, policy, g),
        "evaluation_sweeps": lambda g: evaluation_sweeps(mdp, policy, g, 2),
        "q_values": lambda g: q_values(mdp, np.zeros(3), g),
    }


@pytest.mark.parametrize("name", sorted(evaluation_calls()))
@pytest.mark.parametrize("gamma", BAD_GAMMAS)
def test_bad_gamma_everywhere(name, gamma):
    with pytest.raises(ValueError) as err:
        evaluation_calls()[name](gamma)
    msg = str(err.value)
    assert "gamma (the discount)" in msg and "[0, 1]" in msg and f"got {gamma!r}" in msg


@pytest.mark.parametrize("evaluate", [policy_evaluation, evaluate_exact,
                                      lambda m, p, g: bellman_backup(m, p, np.zeros(3), g)])
def test_policy_not_a_distribution(evaluate):
    mdp = hallway(n_tiles=3)
    with pytest.raises(ValueError, match="distribution over actions in every state.*state 0 sums to 2"):
        evaluate(mdp, [[1, 1, 0], [0, 0, 1], [0, 0, 1]], 0.9)


# --------------------------------------------------------------------------- γ = 1 must terminate

@pytest.mark.parametrize("evaluate", [policy_evaluation, evaluate_exact])
def test_gamma_one_with_stay_put_raises_before_any_sweep(evaluate, monkeypatch):
    import lecture5.evaluation as ev

    sweeps = []
    real = ev._backup
    monkeypatch.setattr(ev, "_backup", lambda *a: sweeps.append(1) or real(*a))
    mdp = hallway(n_tiles=6)
    with pytest.raises(ValueError) as err:
        evaluate(mdp, stay_put(mdp), 1.0)
    assert sweeps == []  # refused up front, never looped to max_sweeps (how fast: make bench)
    msg = str(err.value)
    assert "gamma = 1 needs a policy that reaches a terminal state with probability 1" in msg
    assert "[0, 1, 2, 3, 4]" in msg


def test_gamma_one_names_only_the_stuck_states():
    mdp = hallway(n_tiles=6)
    policy = toward_dock(mdp)
    policy[1] = [0, 1, 0]   # tile 1 freezes; tile 0 walks into it and is stuck too
    with pytest.raises(ValueError, match=r"from states \[0, 1\] no terminal state"):
        policy_evaluation(mdp, policy, 1.0)


def test_gamma_one_without_terminal_states():
    mdp = TabularMDP(P=np.ones((2, 1, 2)) / 2, R=np.ones((2, 1)))
    with pytest.raises(ValueError, match="no terminal state"):
        evaluate_exact(mdp, np.ones((2, 1)), 1.0)


def test_gamma_one_with_a_terminating_random_policy():
    # a random walk that can bump into the wall still reaches the dock with probability 1
    mdp = hallway(n_tiles=6)
    policy = np.full((6, 3), 1 / 3)
    V_exact = evaluate_exact(mdp, policy, 1.0)
    np.testing.assert_allclose(policy_evaluation(mdp, policy, 1.0, max_sweeps=100_000), V_exact, atol=1e-7)
    assert np.all(np.isfinite(V_exact))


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

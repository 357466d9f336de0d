"""Discounted return and rollouts."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lecture5.evaluation import evaluate_exact
from lecture5.mdp import LEFT, RIGHT, STAY, hallway, stay_put, toward_dock
from lecture5.returns import Trajectory, discount_weights, discounted_return, return_bound, rollout
import lecture5 as l5

BAD_GAMMAS = [-0.1, 1.0000001, 2, np.nan, np.inf, "0.9", True, None, [0.9]]
BAD_HORIZONS = [0, -3, 2.5, "10", True, None, np.nan]


# --------------------------------------------------------------------------- discounted return

def test_lecture_return_is_0458():
    assert discounted_return([-0.1, -0.1, -0.1, 1.0], 0.9) == pytest.approx(0.458, abs=1e-12)


def test_return_by_hand():
    # 1 + 0.5*2 + 0.25*4 = 3
    assert discounted_return([1, 2, 4], 0.5) == pytest.approx(3.0)
    # t starts at 0: the first reward is never discounted
    assert discounted_return([5.0], 0.1) == 5.0


def test_gamma_edges():
    rewards = [3.0, -1.0, 2.0]
    assert discounted_return(rewards, 0.0) == 3.0       # myopic: only r_0 counts
    assert discounted_return(rewards, 1.0) == 4.0       # undiscounted sum
    assert discounted_return([], 0.9) == 0.0


def test_a_wrong_convention_would_fail():
    # starting the exponent at t = 1 gives 0.9 * 0.458, not the lecture's number
    rewards = np.array([-0.1, -0.1, -0.1, 1.0])
    wrong = float(np.sum(0.9 ** np.arange(1, 5) * rewards))
    assert abs(wrong - discounted_return(rewards, 0.9)) > 0.04


@settings(max_examples=50, deadline=None)
@given(rewards=st.lists(st.floats(-10, 10), min_size=1, max_size=20), gamma=st.floats(0, 1))
def test_return_recursion(rewards, gamma):
    # G_0 = r_0 + gamma * G_1 (Sutton & Barto eq. 3.9)
    assert discounted_return(rewards, gamma) == pytest.approx(
        rewards[0] + gamma * discounted_return(rewards[1:], gamma), abs=1e-9)


def test_discount_weights():
    np.testing.assert_allclose(discount_weights(0.9, 4), [1, 0.9, 0.81, 0.729])
    assert discount_weights(0.0, 3).tolist() == [1.0, 0.0, 0.0]


def test_return_bound():
    assert return_bound(2.0, 0.5) == pytest.approx(4.0)
    assert return_bound(1.0, 1.0) == np.inf


def test_rewards_must_be_one_dimensional():
    with pytest.raises(ValueError, match=r"rewards must be a 1-D sequence.*got shape \(2, 2\)"):
        discounted_return([[1, 2], [3, 4]], 0.9)


@pytest.mark.parametrize("gamma", BAD_GAMMAS)
def test_return_rejects_bad_gamma(gamma):
    with pytest.raises(ValueError) as err:
        discounted_return([1.0, 2.0], gamma)
    msg = str(err.value)
    assert "gamma (the discount)" in msg and "[0, 1]" in msg and "got" in msg


# --------------------------------------------------------------------------- rollout

def test_rollout_toward_dock_reaches_dock_and_stops():
    mdp = hallway(n_tiles=6)
    traj = rollout(mdp, toward_dock(mdp), start=1, horizon=50, rng=np.random.default_rng(0))
    assert isinstance(traj, Trajectory)
    assert traj.states.tolist() == [1, 2, 3, 4, 5]
    assert traj.actions.tolist() == [RIGHT] * 4
    np.testing.assert_allclose(traj.rewards, [-0.1, -0.1, -0.1, 1.0])
    assert len(traj) == 4
    assert traj.discounted_return(0.9) == pytest.approx(0.458)


def test_rollout_truncated_by_horizon():
    mdp = hallway(n_tiles=6)
    traj = rollout(mdp, stay_put(mdp), start=2, horizon=7, rng=np.random.default_rng(0))
    assert traj.states.tolist() == [2] * 8
    assert traj.actions.tolist() == [STAY] * 7
    assert traj.rewards.tolist() == [0.0] * 7


def test_rollout_from_terminal_is_empty():
    mdp = hallway(n_tiles=3)
    traj = rollout(mdp, toward_dock(mdp), start=2, horizon=5)
    assert traj.states.tolist() == [2] and traj.actions.size == 0 and traj.rewards.size == 0


def random_walk(mdp, p_right=0.8):
    policy = np.zeros((mdp.n_states, mdp.n_actions))
    policy[:, RIGHT], policy[:, LEFT] = p_right, 1 - p_right
    return policy


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), start=st.integers(0, 5), horizon=st.integers(1, 30))
def test_rollout_invariants(seed, start, horizon):
    mdp = hallway(n_tiles=6)
    traj = rollout(mdp, random_walk(mdp), start=start, horizon=horizon, rng=np.random.default_rng(seed))
    assert traj.states.size == traj.actions.size + 1 == traj.rewards.size + 1
    assert traj.states[0] == start and traj.actions.size <= horizon
    # rewards are R[s_t, a_t]; next states follow the (deterministic) moves
    np.testing.assert_array_equal(traj.rewards, mdp.R[traj.states[:-1], traj.actions])
    for s, a, s_next in zip(traj.states[:-1], traj.actions, traj.states[1:]):
        assert mdp.P[s, a, s_next] == 1.0
    # only the last state may be terminal, and the rollout is short only because it got there
    assert not mdp.terminal[traj.states[:-1]].any()
    if traj.actions.size < horizon:
        assert mdp.terminal[traj.states[-1]]
    # zero-probability actions are never taken
    assert STAY not in traj.actions.tolist()


def inverse_cdf_rollout(mdp, policy, start, horizon, rng):
    """The sampling rule rollout documents, written out with numpy: two uniforms a step, a ~ π(·|s) and
    s' ~ p(·|s, a) by inverse CDF (np.searchsorted on the normalised cumulative sums). It is rollout as
    written before its step loop moved to Python lists; benchmarks/bench_library.py times the two."""
    def cdf(p):
        c = np.cumsum(p, axis=-1)
        return c / c[..., -1:]
    cum_pi, cum_P = cdf(np.asarray(policy, dtype=float)), cdf(mdp.P)
    s, states, actions, rewards = start, [start], [], []
    for _ in range(horizon):
        if mdp.terminal[s]:
            break
        u_a, u_s = rng.random(2)
        a = min(int(np.searchsorted(cum_pi[s], u_a, side="right")), mdp.n_actions - 1)
        s_next = min(int(np.searchsorted(cum_P[s, a], u_s, side="right")), mdp.n_states - 1)
        states.append(s_next), actions.append(a), rewards.append(float(mdp.R[s, a]))
        s = s_next
    return states, actions, rewards


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_states=st.integers(2, 7), n_actions=st.integers(1, 4),
       horizon=st.integers(1, 40))
def test_rollout_is_inverse_cdf_sampling_draw_for_draw(seed, n_states, n_actions, horizon):
    """On random MDPs (zero-probability entries included) and policies, rollout takes the same steps as the
    rule written out with numpy from the same seed, and leaves the generator in the same state."""
    gen = np.random.default_rng(seed)
    P = gen.random((n_states, n_actions, n_states)) * (gen.random((n_states, n_actions, n_states)) < 0.6)
    P[..., 0] += P.sum(axis=-1) == 0
    P /= P.sum(axis=-1, keepdims=True)
    policy = gen.random((n_states, n_actions)) * (gen.random((n_states, n_actions)) < 0.7)
    policy[:, -1] += policy.sum(axis=1) == 0
    policy /= policy.sum(axis=1, keepdims=True)
    mdp = l5.TabularMDP(P, gen.normal(size=(n_states, n_actions)), terminal=gen.random(n_states) < 0.2)
    ours, theirs = np.random.default_rng(seed + 1), np.random.default_rng(seed + 1)
    traj = rollout(mdp, policy, start=0, horizon=horizon, rng=ours)
    states, actions, rewards = inverse_cdf_rollout(mdp, policy, 0, horizon, theirs)
    assert traj.states.tolist() == states and traj.actions.tolist() == actions
    assert traj.rewards.tolist() == rewards
    assert ours.random() == theirs.random()


def test_rollout_follows_an_mdp_changed_in_place():
    """An MDP's arrays may be edited in place between rollouts (a student trying a variant): the next
    rollout uses the new P, R and terminal states, not tables kept from the old ones."""
    mdp = hallway(n_tiles=4)
    right = toward_dock(mdp)
    before = rollout(mdp, right, start=0, horizon=10, rng=np.random.default_rng(0))
    assert before.states.tolist() == [0, 1, 2, 3]
    mdp.P[1, RIGHT] = np.eye(mdp.n_states)[0]   # moving right from tile 1 now lands on tile 0
    mdp.R[0, RIGHT] = 5.0
    after = rollout(mdp, right, start=0, horizon=6, rng=np.random.default_rng(0))
    assert after.states.tolist() == [0, 1, 0, 1, 0, 1, 0]
    assert after.rewards.tolist()[::2] == [5.0, 5.0, 5.0]
    mdp.terminal[1] = True
    assert rollout(mdp, right, start=0, horizon=6, rng=np.random.default_rng(0)).states.tolist() == [0, 1]


def test_rollout_seeded_reproducibility():
    mdp = hallway(n_tiles=6)
    policy = random_walk(mdp)
    runs = [rollout(mdp, policy, start=3, horizon=40, rng=np.random.default_rng(seed))
            for seed in (7, 7, 8)]
    a, b, c = runs
    np.testing.assert_array_equal(a.states, b.states)
    np.testing.assert_array_equal(a.actions, b.actions)
    np.testing.assert_array_equal(a.rewards, b.rewards)
    # different seeds give different trajectories (checked over many seeds, not one lucky pair)
    distinct = {tuple(rollout(mdp, policy, 3, 40, np.random.default_rng(s)).states) for s in range(30)}
    assert len(distinct) > 3


def test_rollout_first_action_frequencies():
    mdp = hallway(n_tiles=6)
    policy = random_walk(mdp, p_right=0.8)
    rng = np.random.default_rng(2024)
    n = 4000
    firsts = np.array([rollout(mdp, policy, 3, 1, rng).actions[0] for _ in range(n)])
    freq_right = np.mean(firsts == RIGHT)
    # binomial standard error sqrt(0.8 * 0.2 / n) = 0.0063; allow 5 of them
    assert abs(freq_right - 0.8) < 5 * np.sqrt(0.8 * 0.2 / n)
    assert set(firsts.tolist()) == {LEFT, RIGHT}


def test_rollout_returns_average_to_the_value():
    # Monte Carlo over rollouts agrees with the exact solve (within 4 standard errors)
    mdp = hallway(n_tiles=6)
    policy = random_walk(mdp, p_right=0.7)
    gamma = 0.9
    V = evaluate_exact(mdp, policy, gamma)
    rng = np.random.default_rng(5)
    G = np.array([rollout(mdp, policy, 0, 200, rng).discounted_return(gamma) for _ in range(3000)])
    sem = G.std(ddof=1) / np.sqrt(G.size)
    assert abs(G.mean() - V[0]) < 4 * sem


def test_rollout_default_rng_works():
    mdp = hallway(n_tiles=3)
    assert rollout(mdp, random_walk(mdp), 0, 5).states[0] == 0


@pytest.mark.parametrize("horizon", BAD_HORIZONS)
def test_rollout_rejects_bad_horizon(horizon):
    mdp = hallway(n_tiles=3)
    with pytest.raises(ValueError) as err:
        rollout(mdp, toward_dock(mdp), start=0, horizon=horizon)
    assert "horizon must be a positive integer" in str(err.value)
    assert "got" in str(err.value)


@pytest.mark.parametrize("start", [-1, 3, 1.5, "0", None, True])
def test_rollout_rejects_bad_start(start):
    mdp = hallway(n_tiles=3)
    with pytest.raises(ValueError, match=r"start must be a state index in 0\.\.2; got"):
        rollout(mdp, toward_dock(mdp), start=start, horizon=3)


def test_rollout_rejects_bad_policy():
    mdp = hallway(n_tiles=3)
    with pytest.raises(ValueError, match="distribution over actions"):
        rollout(mdp, np.full((3, 3), 0.5), start=0, horizon=3)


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

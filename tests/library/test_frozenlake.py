"""TabularMDP.from_gymnasium on Gymnasium's real FrozenLake-v1, cross-checked against
episodes run in the environment itself. Gymnasium is optional: these tests skip without it."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

from lecture5.evaluation import evaluate_exact, policy_evaluation, q_values  # noqa: E402
from lecture5.mdp import TabularMDP  # noqa: E402

LEFT, DOWN, RIGHT, UP = range(4)  # FrozenLake's own action order
MOVES = {LEFT: (0, -1), DOWN: (1, 0), RIGHT: (0, 1), UP: (-1, 0)}


def make(is_slippery, **kw):
    return gym.make("FrozenLake-v1", is_slippery=is_slippery, **kw)


def lake_map(env):
    desc = env.unwrapped.desc.astype(str)
    return desc, desc.shape[1]


@pytest.mark.parametrize("is_slippery", [False, True])
def test_converter_structure(is_slippery):
    env = make(is_slippery)
    mdp = TabularMDP.from_gymnasium(env)
    desc, ncol = lake_map(env)
    assert (mdp.n_states, mdp.n_actions) == (16, 4)
    flat = desc.ravel()
    np.testing.assert_array_equal(mdp.terminal, np.isin(flat, ["H", "G"]))
    # the same from the bare table
    bare = TabularMDP.from_gymnasium(env.unwrapped.P)
    np.testing.assert_array_equal(bare.P, mdp.P)
    np.testing.assert_array_equal(bare.R, mdp.R)
    goal = int(np.flatnonzero(flat == "G")[0])
    for s in np.flatnonzero(~mdp.terminal):
        for a in range(4):
            # reward is the probability of stepping onto the goal
            assert mdp.R[s, a] == pytest.approx(mdp.P[s, a, goal])
            # with slipping, the intended move and the two perpendicular ones, 1/3 each
            n_outcomes = len(env.unwrapped.P[s][a])
            assert n_outcomes == (3 if is_slippery else 1)


def intended_next(s, a, ncol, nrow):
    r, c = divmod(s, ncol)
    dr, dc = MOVES[a]
    r, c = min(max(r + dr, 0), nrow - 1), min(max(c + dc, 0), ncol - 1)
    return r * ncol + c


def test_deterministic_lake_matches_the_map():
    env = make(False)
    mdp = TabularMDP.from_gymnasium(env)
    desc, ncol = lake_map(env)
    for s in np.flatnonzero(~mdp.terminal):
        for a in range(4):
            assert mdp.P[s, a, intended_next(s, a, ncol, desc.shape[0])] == 1.0


def test_deterministic_lake_matches_env_steps():
    env = make(False)
    mdp = TabularMDP.from_gymnasium(env)
    env.reset(seed=0)
    for s in np.flatnonzero(~mdp.terminal):
        for a in range(4):
            env.unwrapped.s = int(s)
            s_next, reward, terminated, _, _ = env.step(a)
            assert mdp.P[s, a, s_next] == 1.0
            assert mdp.R[s, a] == reward
            assert bool(mdp.terminal[s_next]) == terminated


def soft_greedy_policy(mdp, gamma, greedy_mass=0.85):
    """Value iteration for a good deterministic policy, softened so the test policy is stochastic."""
    V = np.zeros(mdp.n_states)
    for _ in range(3000):
        V = q_values(mdp, V, gamma).max(axis=1)
    greedy = q_values(mdp, V, gamma).argmax(axis=1)
    policy = np.full((mdp.n_states, mdp.n_actions), (1 - greedy_mass) / (mdp.n_actions - 1))
    policy[np.arange(mdp.n_states), greedy] = greedy_mass
    return policy


@pytest.mark.parametrize("is_slippery", [False, True])
def test_value_matches_monte_carlo_in_the_real_env(is_slippery):
    gamma = 0.99
    # a long time limit, so truncation changes the return by at most 0.99**2000 ~ 2e-9
    env = make(is_slippery, max_episode_steps=2000)
    mdp = TabularMDP.from_gymnasium(env)
    policy = soft_greedy_policy(mdp, gamma)
    V = evaluate_exact(mdp, policy, gamma)
    np.testing.assert_allclose(policy_evaluation(mdp, policy, gamma), V, atol=1e-8)

    rng = np.random.default_rng(11 + is_slippery)
    env.reset(seed=7)
    returns = []
    for _ in range(1000):
        s, _ = env.reset()
        G, discount = 0.0, 1.0
        while True:
            a = int(rng.choice(4, p=policy[s]))
            s, reward, terminated, truncated, _ = env.step(a)
            G += discount * reward
            discount *= gamma
            if terminated or truncated:
                break
        returns.append(G)
    returns = np.array(returns)
    sem = returns.std(ddof=1) / np.sqrt(returns.size)
    assert V[0] > 0.05                      # a policy that reaches the goal often enough to test
    assert abs(returns.mean() - V[0]) < 4 * sem


def test_gamma_one_on_the_lake_is_the_success_probability():
    # every policy with full support ends in a hole or the goal, so gamma = 1 is allowed,
    # and V(start) is the probability of reaching the goal
    mdp = TabularMDP.from_gymnasium(make(True))
    uniform = np.full((16, 4), 0.25)
    V = evaluate_exact(mdp, uniform, 1.0)
    assert 0.0 < V[0] < 0.1
    np.testing.assert_allclose(policy_evaluation(mdp, uniform, 1.0), V, atol=1e-8)

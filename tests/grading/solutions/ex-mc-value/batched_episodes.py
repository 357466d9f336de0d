def mc_value(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    """Average discounted return of n_episodes rollouts of policy from start."""
    policy = np.asarray(policy, dtype=float)
    cum_pi = np.cumsum(policy, axis=1)
    cum_P = np.cumsum(mdp.P, axis=2)
    state = np.full(n_episodes, start)
    value = np.zeros(n_episodes)
    weight = 1.0
    for _ in range(horizon):
        alive = ~mdp.terminal[state]
        if not alive.any():
            break
        u = rng.random(n_episodes)
        act = np.minimum((u[:, None] > cum_pi[state]).sum(axis=1), mdp.n_actions - 1)
        value += np.where(alive, weight * mdp.R[state, act], 0.0)
        v = rng.random(n_episodes)
        nxt = np.minimum((v[:, None] > cum_P[state, act]).sum(axis=1), mdp.n_states - 1)
        state = np.where(alive, nxt, state)
        weight *= gamma
    return float(value.mean())

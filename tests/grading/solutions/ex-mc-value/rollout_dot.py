def mc_value(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    """Average discounted return of n_episodes rollouts of policy from start."""
    returns = np.empty(n_episodes)
    for i in range(n_episodes):
        r = np.asarray(l5.rollout(mdp, policy, start, horizon, rng).rewards, dtype=float)
        returns[i] = gamma ** np.arange(len(r)) @ r
    return float(returns.mean())

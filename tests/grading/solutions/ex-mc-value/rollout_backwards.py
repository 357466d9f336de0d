def mc_value(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    """Average discounted return of n_episodes rollouts of policy from start."""
    estimate = 0.0
    for n in range(1, n_episodes + 1):
        traj = l5.rollout(mdp, policy, start, horizon, rng)
        g = 0.0
        for r in traj.rewards[::-1]:
            g = r + gamma * g
        estimate += (g - estimate) / n      # running mean of the returns
    return estimate

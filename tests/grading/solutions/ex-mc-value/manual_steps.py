def mc_value(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    """Average discounted return of n_episodes rollouts of policy from start."""
    total = 0.0
    for episode in range(n_episodes):
        s, discount, G = start, 1.0, 0.0
        for t in range(horizon):
            if mdp.terminal[s]:
                break
            a = rng.choice(mdp.n_actions, p=policy[s])
            G += discount * mdp.R[s, a]
            discount *= gamma
            s = rng.choice(mdp.n_states, p=mdp.P[s, a])
        total += G
    return total / n_episodes

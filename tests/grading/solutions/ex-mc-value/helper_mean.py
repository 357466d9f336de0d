def one_return(mdp, policy, s, gamma, rng, horizon):
    """The discounted return of one episode sampled from s."""
    G, w = 0.0, 1.0
    for _ in range(horizon):
        if mdp.terminal[s]:
            return G
        a = rng.choice(mdp.n_actions, p=policy[s])
        G, w = G + w * mdp.R[s, a], w * gamma
        s = rng.choice(mdp.n_states, p=mdp.P[s, a])
    return G


def mc_value(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    """Average discounted return of n_episodes rollouts of policy from start."""
    samples = [one_return(mdp, policy, start, gamma, rng, horizon) for _ in range(n_episodes)]
    return float(np.mean(samples))

def mc_value(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    """Average discounted return of n_episodes rollouts of policy from start."""
    def ret(s, steps_left):
        # G(s) = r + gamma * G(s'), 0 at the dock or when time runs out
        if steps_left == 0 or mdp.terminal[s]:
            return 0.0
        a = rng.choice(mdp.n_actions, p=policy[s])
        s_next = rng.choice(mdp.n_states, p=mdp.P[s, a])
        return mdp.R[s, a] + gamma * ret(s_next, steps_left - 1)

    return sum(ret(start, horizon) for _ in range(n_episodes)) / n_episodes

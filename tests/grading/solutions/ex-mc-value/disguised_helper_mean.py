def mc_value(mdp, policy, start, gamma, n_episodes, rng, horizon=200):
    """Average discounted return of n_episodes rollouts of policy from start."""
    draws = [episode_value(mdp, policy, start, gamma, rng, horizon) for _ in range(n_episodes)]
    return float(np.mean(draws))


def episode_value(env, pi, state, discount, gen, max_steps):
    # discounted sum of one sampled episode
    ret, scale = 0.0, 1.0
    for _ in range(max_steps):
        if env.terminal[state]:
            return ret
        act = gen.choice(env.n_actions, p=pi[state])
        ret, scale = ret + scale * env.R[state, act], scale * discount
        state = gen.choice(env.n_states, p=env.P[state, act])
    return ret

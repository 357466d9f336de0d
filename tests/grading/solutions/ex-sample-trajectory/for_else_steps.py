def sample_trajectory(mdp, policy, start, horizon, rng):
    """The states s_0, ..., s_T that `policy` visits from `start`, for at most `horizon` steps."""
    path = [start]
    current = start
    for step in range(1, horizon + 1):
        if mdp.terminal[current]:
            break
        probs_a = policy[current]
        act = rng.choice(np.arange(mdp.n_actions), p=probs_a)
        probs_s = mdp.P[current][act]
        current = rng.choice(np.arange(mdp.n_states), p=probs_s).item()
        path += [current]
    return path

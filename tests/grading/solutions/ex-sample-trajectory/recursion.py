def sample_trajectory(mdp, policy, start, horizon, rng):
    """The states s_0, ..., s_T that `policy` visits from `start`, for at most `horizon` steps."""
    if horizon == 0 or mdp.terminal[start]:
        return [int(start)]
    a = rng.choice(mdp.n_actions, p=policy[start])
    nxt = rng.choice(mdp.n_states, p=mdp.P[start, a])
    return [int(start)] + sample_trajectory(mdp, policy, int(nxt), horizon - 1, rng)

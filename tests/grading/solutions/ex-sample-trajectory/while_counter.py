def sample_trajectory(mdp, policy, start, horizon, rng):
    """The states s_0, ..., s_T that `policy` visits from `start`, for at most `horizon` steps."""
    visited = [start]
    state = start
    steps = 0
    while steps < horizon and not mdp.terminal[state]:
        action = rng.choice(mdp.n_actions, p=policy[state])
        state = int(rng.choice(mdp.n_states, p=mdp.P[state, action]))
        visited.append(state)
        steps += 1
    return visited

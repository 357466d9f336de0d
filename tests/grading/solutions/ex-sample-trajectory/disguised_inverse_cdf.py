def sample_trajectory(mdp, policy, start, horizon, rng):
    """The states s_0, ..., s_T that `policy` visits from `start`, for at most `horizon` steps."""
    seq = [start]
    for k in range(horizon):
        here = seq[-1]
        if mdp.terminal[here]:
            break
        act = pick(policy[here], rng.random())
        seq.append(pick(mdp.P[here, act], rng.random()))
    return seq


def pick(dist, x):
    # sample an index by inverting the cumulative distribution
    c = np.cumsum(dist)
    return min(int(np.searchsorted(c, x, side="right")), len(c) - 1)

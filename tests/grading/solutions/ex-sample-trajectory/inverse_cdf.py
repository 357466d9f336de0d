def draw(probabilities, u):
    """Index i with cumulative probability just above u (inverse-CDF sampling)."""
    cdf = np.cumsum(probabilities)
    return min(int(np.searchsorted(cdf, u, side="right")), len(cdf) - 1)


def sample_trajectory(mdp, policy, start, horizon, rng):
    """The states s_0, ..., s_T that `policy` visits from `start`, for at most `horizon` steps."""
    traj = [start]
    for t in range(horizon):
        s = traj[-1]
        if mdp.terminal[s]:
            break
        a = draw(policy[s], rng.random())
        traj.append(draw(mdp.P[s, a], rng.random()))
    return traj

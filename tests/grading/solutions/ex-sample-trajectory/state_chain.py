def sample_trajectory(mdp, policy, start, horizon, rng):
    """The states s_0, ..., s_T that `policy` visits from `start`, for at most `horizon` steps."""
    # marginalise the action: P_pi[s, s'] = sum_a pi(a|s) P[s, a, s']
    P_pi = np.einsum("sa,sat->st", np.asarray(policy, dtype=float), mdp.P)
    out = [int(start)]
    for _ in range(horizon):
        if mdp.terminal[out[-1]]:
            break
        p = P_pi[out[-1]]
        out.append(int(rng.choice(len(p), p=p / p.sum())))
    return out

def walk(mdp, policy, s, rng):
    """Endless walk: yields s_0, s_1, ... and stays on a terminal state once there."""
    while True:
        yield s
        if mdp.terminal[s]:
            return
        a = rng.choice(len(policy[s]), p=policy[s])
        s = int(rng.choice(len(mdp.P[s, a]), p=mdp.P[s, a]))


def sample_trajectory(mdp, policy, start, horizon, rng):
    """The states s_0, ..., s_T that `policy` visits from `start`, for at most `horizon` steps."""
    from itertools import islice
    return list(islice(walk(mdp, policy, start, rng), horizon + 1))

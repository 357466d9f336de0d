def bellman_backup(mdp, policy, V, gamma):
    """One synchronous sweep V <- r_pi + gamma P_pi V, with terminal states held at 0."""
    Q = mdp.R + gamma * (mdp.P @ np.asarray(V, dtype=float))   # Q[s, a]
    V_next = (np.asarray(policy) * Q).sum(axis=1)
    return np.where(mdp.terminal, 0.0, V_next)

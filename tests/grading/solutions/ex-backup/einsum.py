def bellman_backup(mdp, policy, V, gamma):
    """One synchronous sweep V <- r_pi + gamma P_pi V, with terminal states held at 0."""
    pi = np.asarray(policy, dtype=float)
    r_pi = np.sum(pi * mdp.R, axis=1)
    P_pi = np.einsum("sa,sat->st", pi, mdp.P)
    out = r_pi + gamma * P_pi @ np.asarray(V, dtype=float)
    out[mdp.terminal] = 0.0
    return out

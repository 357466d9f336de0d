def bellman_backup(mdp, policy, V, gamma):
    """One synchronous sweep V <- r_pi + gamma P_pi V, with terminal states held at 0."""
    V = np.asarray(V, dtype=float)
    V_new = np.zeros_like(V)
    for s in range(len(V)):
        if not mdp.terminal[s]:
            V_new[s] = policy[s] @ (mdp.R[s] + gamma * mdp.P[s] @ V)
    return V_new

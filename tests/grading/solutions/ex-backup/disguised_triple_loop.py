def bellman_backup(mdp, policy, V, gamma):
    """One synchronous sweep V <- r_pi + gamma P_pi V, with terminal states held at 0."""
    ns, na = mdp.n_states, mdp.n_actions
    out = [0.0] * ns
    for i in range(ns):
        if mdp.terminal[i]:
            out[i] = 0.0
            continue
        tot = 0.0
        for j in range(na):
            nxt = 0.0
            for k in range(ns):
                nxt += mdp.P[i, j, k] * V[k]
            tot += policy[i][j] * (mdp.R[i, j] + gamma * nxt)
        out[i] = tot
    return np.array(out)

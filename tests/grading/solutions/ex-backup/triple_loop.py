def bellman_backup(mdp, policy, V, gamma):
    """One synchronous sweep V <- r_pi + gamma P_pi V, with terminal states held at 0."""
    n_s, n_a = mdp.n_states, mdp.n_actions
    new_values = [0.0] * n_s
    for s in range(n_s):
        if mdp.terminal[s]:
            new_values[s] = 0.0
            continue
        acc = 0.0
        for a in range(n_a):
            future = 0.0
            for s2 in range(n_s):
                future += mdp.P[s, a, s2] * V[s2]
            acc += policy[s][a] * (mdp.R[s, a] + gamma * future)
        new_values[s] = acc
    return np.array(new_values)

def expected_value(mdp, pi_s, s, V, gamma):
    """sum_a pi(a|s) (R[s, a] + gamma sum_s' P[s, a, s'] V[s'])"""
    return sum(p_a * (mdp.R[s, a] + gamma * float(np.dot(mdp.P[s, a], V)))
               for a, p_a in enumerate(pi_s))


def bellman_backup(mdp, policy, V, gamma):
    """One synchronous sweep V <- r_pi + gamma P_pi V, with terminal states held at 0."""
    return np.array([0.0 if mdp.terminal[s] else expected_value(mdp, policy[s], s, V, gamma)
                     for s in range(mdp.n_states)])

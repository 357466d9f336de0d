def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    """Sweep bellman_backup from V = 0 until the largest change of a sweep is below tol."""
    V = np.zeros(mdp.n_states)
    for sweep in range(100_000):
        V_next = bellman_backup(mdp, policy, V, gamma)
        change = np.abs(V_next - V).max()
        V = V_next
        if change < tol:
            break
    return V

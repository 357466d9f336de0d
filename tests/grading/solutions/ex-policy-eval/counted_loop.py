def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    """Sweep bellman_backup from V = 0 until the largest change of a sweep is below tol."""
    n = mdp.n_states
    v = np.zeros(n)
    iterations = 0
    converged = False
    while not converged:
        v_new = bellman_backup(mdp, policy, v, gamma)
        iterations += 1
        converged = bool(np.all(np.abs(v_new - v) < tol))
        v = v_new
    print(f"policy evaluation converged after {iterations} sweeps")
    return v

def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    """Sweep bellman_backup from V = 0 until the largest change of a sweep is below tol."""
    values = np.zeros(mdp.n_states)
    delta = np.inf
    while delta >= tol:
        old = values
        values = bellman_backup(mdp, policy, old, gamma)
        delta = np.linalg.norm(values - old, ord=np.inf)
    return values

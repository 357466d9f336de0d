def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    """Sweep bellman_backup from V = 0 until the largest change of a sweep is below tol."""
    return _sweep_until(mdp, policy, gamma, tol, np.zeros(mdp.n_states))


def _sweep_until(mdp, policy, gamma, tol, values):
    updated = bellman_backup(mdp, policy, values, gamma)
    if np.max(np.abs(updated - values)) < tol:
        return updated
    return _sweep_until(mdp, policy, gamma, tol, updated)

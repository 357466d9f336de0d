def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    """Sweep bellman_backup from V = 0 until the largest change of a sweep is below tol."""
    history = [np.zeros(mdp.n_states)]
    while len(history) < 2 or np.max(np.abs(history[-1] - history[-2])) >= tol:
        history.append(bellman_backup(mdp, policy, history[-1], gamma))
    return history[-1]

def sweeps(mdp, policy, gamma):
    """V_0 = 0, V_1, V_2, ...: the successive sweeps."""
    V = np.zeros(mdp.n_states)
    while True:
        yield V
        V = bellman_backup(mdp, policy, V, gamma)


def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    """Sweep bellman_backup from V = 0 until the largest change of a sweep is below tol."""
    previous = None
    for current in sweeps(mdp, policy, gamma):
        if previous is not None and max(abs(a - b) for a, b in zip(current, previous)) < tol:
            return current
        previous = current

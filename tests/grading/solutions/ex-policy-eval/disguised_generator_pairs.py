def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    """Sweep bellman_backup from V = 0 until the largest change of a sweep is below tol."""
    last = None
    for vals in value_iterates(mdp, policy, gamma):
        if last is not None and max(abs(x - y) for x, y in zip(vals, last)) < tol:
            return vals
        last = vals


def value_iterates(model, pi, discount):
    # the sequence of sweeps, starting at zero
    values = np.zeros(model.n_states)
    while True:
        yield values
        values = bellman_backup(model, pi, values, discount)

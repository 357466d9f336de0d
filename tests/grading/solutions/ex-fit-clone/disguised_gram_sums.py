def fit_clone(states, actions):
    """Least-squares weights w (shape (3,)) of a linear clone on features (offset, heading, 1)."""
    M = np.zeros((3, 3))
    v = np.zeros(3)
    for st, act in zip(states, actions):
        f = feat(st)
        M += np.outer(f, f)
        v += f * act
    return np.linalg.solve(M, v)


def feat(x):
    # the clone's features
    return np.array([x[0], x[1], 1.0])

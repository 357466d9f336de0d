def features(state):
    """phi(s) = (offset, heading, 1)"""
    return np.array([state[0], state[1], 1.0])


def fit_clone(states, actions):
    """Least-squares weights w (shape (3,)) of a linear clone on features (offset, heading, 1)."""
    G = np.zeros((3, 3))   # sum of phi phi^T
    h = np.zeros(3)        # sum of phi * a
    for s, a in zip(states, actions):
        phi = features(s)
        G += np.outer(phi, phi)
        h += phi * a
    return np.linalg.solve(G, h)

def fit_clone(states, actions):
    """Least-squares weights w (shape (3,)) of a linear clone on features (offset, heading, 1)."""
    X = np.asarray(states, dtype=float)
    y = np.asarray(actions, dtype=float)
    Phi = np.hstack([X, np.ones((X.shape[0], 1))])
    return np.linalg.solve(Phi.T @ Phi, Phi.T @ y)

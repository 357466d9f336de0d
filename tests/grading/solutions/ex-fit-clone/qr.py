def fit_clone(states, actions):
    """Least-squares weights w (shape (3,)) of a linear clone on features (offset, heading, 1)."""
    S = np.asarray(states, dtype=float)
    design = np.column_stack((S, np.ones_like(S[:, 0])))
    Q, Rm = np.linalg.qr(design)
    return np.linalg.solve(Rm, Q.T @ np.asarray(actions, dtype=float))

def fit_clone(states, actions):
    """Least-squares weights w (shape (3,)) of a linear clone on features (offset, heading, 1)."""
    feats = np.c_[np.asarray(states, float), np.ones(len(states))]
    w = np.linalg.pinv(feats) @ np.asarray(actions, float)
    return w

def fit_clone(states, actions):
    """Least-squares weights w (shape (3,)) of a linear clone on features (offset, heading, 1)."""
    phi = np.array([[y, theta, 1.0] for y, theta in np.asarray(states)])
    return np.linalg.lstsq(phi, np.ravel(actions), rcond=None)[0]

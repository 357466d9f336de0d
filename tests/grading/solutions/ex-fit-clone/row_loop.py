def fit_clone(states, actions):
    """Least-squares weights w (shape (3,)) of a linear clone on features (offset, heading, 1)."""
    rows = []
    for offset, heading in states:
        rows.append([offset, heading, 1.0])
    A = np.array(rows)
    b = np.array(actions, dtype=float)
    solution, residuals, rank, sv = np.linalg.lstsq(A, b, rcond=None)
    return solution

def hallway_arrays(n_tiles):
    """P, shape (n_tiles, 3, n_tiles), and R, shape (n_tiles, 3), of the hallway, built by hand."""
    idx = np.arange(n_tiles - 1)              # every tile but the dock
    P = np.zeros((n_tiles, 3, n_tiles))
    P[idx, 0, np.maximum(idx - 1, 0)] = 1
    P[idx, 1, idx] = 1
    P[idx, 2, idx + 1] = 1
    P[-1, :, -1] = 1
    R = np.zeros((n_tiles, 3))
    R[:-1, [0, 2]] = -0.1
    R[-2, 2] = 1.0
    return P, R

def hallway_arrays(n_tiles):
    """P, shape (n_tiles, 3, n_tiles), and R, shape (n_tiles, 3), of the hallway, built by hand."""
    n = n_tiles
    stay = np.eye(n)
    right = np.eye(n, k=1)
    right[n - 1, n - 1] = 1.0
    left = np.eye(n, k=-1)
    left[0, 0] = 1.0
    P = np.stack([left, stay, right], axis=1)
    P[n - 1] = 0.0
    P[n - 1, :, n - 1] = 1.0
    R = np.zeros((n, 3))
    R[: n - 1, 0] = -0.1
    R[: n - 1, 2] = -0.1
    R[n - 2, 2] += 1.1
    return P, R

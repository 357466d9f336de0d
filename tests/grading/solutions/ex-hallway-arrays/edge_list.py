def transitions(n_tiles):
    """Yield (state, action, next_state, reward) for every edge of the hallway."""
    end = n_tiles - 1
    for s in range(end):
        yield s, 0, max(0, s - 1), -0.1
        yield s, 1, s, 0.0
        yield s, 2, s + 1, (1.0 if s + 1 == end else -0.1)
    for a in range(3):
        yield end, a, end, 0.0


def hallway_arrays(n_tiles):
    """P, shape (n_tiles, 3, n_tiles), and R, shape (n_tiles, 3), of the hallway, built by hand."""
    P = np.zeros((n_tiles, 3, n_tiles))
    R = np.zeros((n_tiles, 3))
    for s, a, s2, r in transitions(n_tiles):
        P[s, a, s2] += 1.0
        R[s, a] = r
    return P, R

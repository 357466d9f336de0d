LEFT, STAY, RIGHT = 0, 1, 2


def next_tile(s, a, n):
    if s == n - 1:
        return s
    return {LEFT: max(s - 1, 0), STAY: s, RIGHT: s + 1}[a]


def reward(s, a, n):
    if s == n - 1 or a == STAY:
        return 0.0
    return 1.0 if next_tile(s, a, n) == n - 1 else -0.1


def hallway_arrays(n_tiles):
    """P, shape (n_tiles, 3, n_tiles), and R, shape (n_tiles, 3), of the hallway, built by hand."""
    eye = np.eye(n_tiles)
    P = np.array([[eye[next_tile(s, a, n_tiles)] for a in (LEFT, STAY, RIGHT)] for s in range(n_tiles)])
    R = np.array([[reward(s, a, n_tiles) for a in (LEFT, STAY, RIGHT)] for s in range(n_tiles)])
    return P, R

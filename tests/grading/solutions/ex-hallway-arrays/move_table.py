def hallway_arrays(n_tiles):
    """P, shape (n_tiles, 3, n_tiles), and R, shape (n_tiles, 3), of the hallway, built by hand."""
    moves = {0: -1, 1: 0, 2: +1}      # action -> step along the hallway
    dock = n_tiles - 1
    P = np.zeros((n_tiles, len(moves), n_tiles))
    R = np.zeros((n_tiles, len(moves)))
    for tile in range(n_tiles):
        for action, step in moves.items():
            if tile == dock:
                landing = dock
            else:
                landing = int(np.clip(tile + step, 0, dock))
            P[tile, action, landing] = 1.0
            if tile != dock and step != 0:
                R[tile, action] = 1.0 if landing == dock else -0.1
    return P, R

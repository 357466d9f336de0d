def hallway_arrays(n_tiles):
    """P, shape (n_tiles, 3, n_tiles), and R, shape (n_tiles, 3), of the hallway, built by hand."""
    P = np.zeros((n_tiles, 3, n_tiles))
    R = np.zeros((n_tiles, 3))
    last = n_tiles - 1
    for s in range(n_tiles):
        for a in range(3):
            if s == last:
                P[s, a, s] = 1.0          # the dock is absorbing, no reward
                continue
            if a == 0:
                target = s - 1 if s > 0 else 0
            elif a == 1:
                target = s
            else:
                target = s + 1
            P[s, a, target] = 1.0
            if a == 1:
                R[s, a] = 0.0
            elif target == last:
                R[s, a] = 1.0
            else:
                R[s, a] = -0.1
    return P, R

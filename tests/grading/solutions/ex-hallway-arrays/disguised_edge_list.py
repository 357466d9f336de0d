def hallway_arrays(n_tiles):
    """P, shape (n_tiles, 3, n_tiles), and R, shape (n_tiles, 3), of the hallway, built by hand."""
    T = np.zeros((n_tiles, 3, n_tiles))
    rew = np.zeros((n_tiles, 3))
    for x, u, y, payoff in edges(n_tiles):
        T[x, u, y] += 1.0
        rew[x, u] = payoff
    return T, rew


def edges(size):
    # every (tile, action, next tile, reward) of the corridor
    goal = size - 1
    for tile in range(goal):
        yield tile, 0, max(0, tile - 1), -0.1
        yield tile, 1, tile, 0.0
        yield tile, 2, tile + 1, (1.0 if tile + 1 == goal else -0.1)
    for act in range(3):
        yield goal, act, goal, 0.0

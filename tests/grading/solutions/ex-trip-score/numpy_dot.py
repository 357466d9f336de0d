def trip_score(gamma, start=0):
    """Discounted score of walking right from tile `start` to the dock of the 6-tile hallway."""
    moves = 5 - start
    r = np.full(moves, -0.1)
    r[-1] = 1.0
    weights = gamma ** np.arange(moves)
    return float(np.dot(weights, r))

def trip_score(gamma, start=0):
    """Discounted score of walking right from tile `start` to the dock of the 6-tile hallway."""
    n = 5 - start          # moves to the dock; the first n - 1 cost 0.1 each
    if gamma == 1.0:
        cost_part = -0.1 * (n - 1)
    else:
        cost_part = -0.1 * (1 - gamma ** (n - 1)) / (1 - gamma)
    return cost_part + gamma ** (n - 1) * 1.0

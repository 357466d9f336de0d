def trip_score(gamma, start=0):
    """Discounted score of walking right from tile `start` to the dock of the 6-tile hallway."""
    # from tile 4 the next move reaches the dock and pays +1
    if start >= 4:
        return 1.0
    # otherwise: pay the step now, the rest of the trip one step later
    return -0.1 + gamma * trip_score(gamma, start + 1)

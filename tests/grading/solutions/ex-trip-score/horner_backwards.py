def trip_score(gamma, start=0):
    """Discounted score of walking right from tile `start` to the dock of the 6-tile hallway."""
    # work backwards from the dock: G_t = r_t + gamma * G_{t+1}
    g = 0.0
    for tile in reversed(range(start, 5)):
        reward = 1.0 if tile == 4 else -0.1
        g = reward + gamma * g
    return g

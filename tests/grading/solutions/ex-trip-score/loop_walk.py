def trip_score(gamma, start=0):
    """Discounted score of walking right from tile `start` to the dock of the 6-tile hallway."""
    score = 0.0
    discount = 1.0
    tile = start
    while tile < 5:
        tile += 1
        if tile == 5:
            score += discount * 1.0
        else:
            score += discount * (-0.1)
        discount *= gamma
    return score

DOCK = 5
STEP_COST, DOCK_REWARD = -0.1, 1.0


def rewards_of_trip(first_tile):
    """The reward of each move right from first_tile until the dock."""
    return [DOCK_REWARD if tile + 1 == DOCK else STEP_COST for tile in range(first_tile, DOCK)]


def trip_score(gamma, start=0):
    """Discounted score of walking right from tile `start` to the dock of the 6-tile hallway."""
    return sum(reward * gamma ** step for step, reward in enumerate(rewards_of_trip(start)))

def trip_score(gamma, start=0):
    """Discounted score of walking right from tile `start` to the dock of the 6-tile hallway."""
    return sum(r * gamma ** k for k, r in enumerate(move_payoffs(start)))


def move_payoffs(origin):
    # what each move to the right pays, until the robot docks
    return [GOAL_PAY if t + 1 == GOAL else COST for t in range(origin, GOAL)]


COST, GOAL_PAY = -0.1, 1.0
GOAL = 5

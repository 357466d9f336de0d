from functools import reduce


def discounted_return(rewards, gamma):
    """G = sum over t of gamma**t * rewards[t], with t starting at 0."""
    return reduce(lambda acc, r: r + gamma * acc, list(rewards)[::-1], 0.0)

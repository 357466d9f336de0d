def discounted_return(rewards, gamma):
    """G = sum over t of gamma**t * rewards[t], with t starting at 0."""
    rewards = list(rewards)
    if not rewards:
        return 0.0
    head, tail = rewards[0], rewards[1:]
    return float(head) + gamma * discounted_return(tail, gamma)

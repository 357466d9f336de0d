def discounted_return(rewards, gamma):
    """G = sum over t of gamma**t * rewards[t], with t starting at 0."""
    total = 0.0
    for t, r in enumerate(rewards):
        total = total + (gamma ** t) * r
    return float(total)

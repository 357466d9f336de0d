def discounted_return(rewards, gamma):
    """G = sum over t of gamma**t * rewards[t], with t starting at 0."""
    n = len(rewards)
    i = 0
    weight = 1.0
    result = 0.0
    while i < n:
        result += weight * float(rewards[i])
        weight = weight * gamma
        i += 1
    return result

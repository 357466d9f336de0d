def discounted_return(rewards, gamma):
    """G = sum over t of gamma**t * rewards[t], with t starting at 0."""
    k = 0
    disc = 1.0
    acc = 0.0
    length = len(rewards)
    while k < length:
        acc += disc * float(rewards[k])
        disc = disc * gamma
        k += 1
    return acc

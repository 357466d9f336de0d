def discounted_return(rewards, gamma):
    """G = sum over t of gamma**t * rewards[t], with t starting at 0."""
    r = np.asarray(rewards, dtype=float)
    discounts = np.power(gamma, np.arange(r.size))
    return float(np.sum(discounts * r))

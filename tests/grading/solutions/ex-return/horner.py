def discounted_return(rewards, gamma):
    """G = sum over t of gamma**t * rewards[t], with t starting at 0."""
    G = 0.0
    for r in reversed(list(rewards)):   # G_t = r_t + gamma * G_{t+1}
        G = r + gamma * G
    return G

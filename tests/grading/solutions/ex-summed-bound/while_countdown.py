def summed_bound(epsilon, horizon):
    """The per-step bounds epsilon * t, added up over the steps t = 1, ..., horizon."""
    bound, t = 0.0, horizon
    while t > 0:
        bound = bound + epsilon * t   # the bound at step t
        t -= 1
    return bound

def summed_bound(epsilon, horizon):
    """The per-step bounds epsilon * t, added up over the steps t = 1, ..., horizon."""
    return sum(epsilon * t for t in range(1, horizon + 1))

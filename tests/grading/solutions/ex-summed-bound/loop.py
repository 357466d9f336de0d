def summed_bound(epsilon, horizon):
    """The per-step bounds epsilon * t, added up over the steps t = 1, ..., horizon."""
    total = 0.0
    for t in range(1, horizon + 1):
        total += epsilon * t
    return total

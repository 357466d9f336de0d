def summed_bound(epsilon, horizon):
    """The per-step bounds epsilon * t, added up over the steps t = 1, ..., horizon."""
    return epsilon * horizon * (horizon + 1) / 2

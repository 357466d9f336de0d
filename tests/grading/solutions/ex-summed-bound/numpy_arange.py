def summed_bound(epsilon, horizon):
    """The per-step bounds epsilon * t, added up over the steps t = 1, ..., horizon."""
    steps = np.arange(1, horizon + 1)
    return float(epsilon * steps.sum())

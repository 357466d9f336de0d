def summed_bound(epsilon, horizon):
    """The per-step bounds epsilon * t, added up over the steps t = 1, ..., horizon."""
    return epsilon * _add_up(1, horizon)


def _add_up(a, b):
    # a + ... + b, divide and conquer
    if a > b:
        return 0
    if a == b:
        return a
    m = (a + b) // 2
    return _add_up(a, m) + _add_up(m + 1, b)

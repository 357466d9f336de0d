def _sum_range(lo, hi):
    """lo + (lo + 1) + ... + hi, by splitting the range in halves."""
    if lo > hi:
        return 0
    if lo == hi:
        return lo
    mid = (lo + hi) // 2
    return _sum_range(lo, mid) + _sum_range(mid + 1, hi)


def summed_bound(epsilon, horizon):
    """The per-step bounds epsilon * t, added up over the steps t = 1, ..., horizon."""
    return epsilon * _sum_range(1, horizon)

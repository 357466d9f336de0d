"""Timing helpers shared by the widget benchmarks: repeated wall-clock samples and one printed line."""

from __future__ import annotations

import statistics
import time


def times(fn, repeats: int) -> list[float]:
    """Wall-clock milliseconds of ``fn(i)`` for i = 0 .. repeats - 1."""
    out = []
    for i in range(repeats):
        t0 = time.perf_counter()
        fn(i)
        out.append((time.perf_counter() - t0) * 1e3)
    return out


def line(name: str, ms: list[float], width: int = 56) -> float:
    """Print the median and 90th percentile of ``ms``; return the median."""
    ms = sorted(ms)
    p90 = ms[int(0.9 * (len(ms) - 1))]
    print(f"{name:{width}s} median {statistics.median(ms):7.2f} ms   p90 {p90:7.2f} ms   (n={len(ms)})")
    return statistics.median(ms)

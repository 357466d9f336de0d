"""Timing helpers shared by the widget benchmarks: repeated wall-clock samples and one printed line."""

from __future__ import annotations

import statistics
import time


def times(fn, repeats: int, clock=time.perf_counter) -> list[float]:
    """Milliseconds of ``fn(i)`` for i = 0 .. repeats - 1, by ``clock`` (wall time; ``time.process_time`` for CPU)."""
    out = []
    for i in range(repeats):
        t0 = clock()
        fn(i)
        out.append((clock() - t0) * 1e3)
    return out


def side_by_side(fns: dict, repeats: int) -> dict:
    """Time several ways of doing the same thing interleaved (``a(0), b(0), a(1), b(1), ...``).

    Interleaving puts every variant under the same load of a shared machine.
    Returns ``{name: (wall ms list, CPU ms list)}``.
    """
    out = {name: ([], []) for name in fns}
    for i in range(repeats):
        for name, fn in fns.items():
            w0, c0 = time.perf_counter(), time.process_time()
            fn(i)
            out[name][0].append((time.perf_counter() - w0) * 1e3)
            out[name][1].append((time.process_time() - c0) * 1e3)
    return out


def line(name: str, ms: list[float], width: int = 56) -> float:
    """Print the median and 90th percentile of ``ms``; return the median."""
    ms = sorted(ms)
    p90 = ms[int(0.9 * (len(ms) - 1))]
    print(f"{name:{width}s} median {statistics.median(ms):7.2f} ms   p90 {p90:7.2f} ms   (n={len(ms)})")
    return statistics.median(ms)


def wall_cpu_lines(name: str, samples: tuple, width: int = 56) -> tuple[float, float]:
    """Print a wall-time line and a CPU-time line for ``samples`` = (wall ms, CPU ms); return both medians."""
    return line(f"{name} (wall)", samples[0], width), line(f"{name} (CPU)", samples[1], width)

"""Run every benchmarks/bench_*.py, in name order, each in its own interpreter.

Usage: python benchmarks/run.py [SUBSTRING ...]

With substrings, only the benchmark files whose names contain one of them run
(``python benchmarks/run.py library``). Each file's output is printed under a
header. A benchmark that fails prints its error; the others still run, and this
script exits non-zero at the end.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def main(argv: list[str]) -> int:
    files = sorted(HERE.glob("bench_*.py"))
    if argv:
        files = [f for f in files if any(word in f.name for word in argv)]
    if not files:
        print(f"no benchmarks/bench_*.py matched {argv}" if argv else "no benchmarks/bench_*.py found")
        return 1
    failed = []
    for path in files:
        print(f"\n=== {path.name} ===", flush=True)
        start = time.perf_counter()
        # the child's stderr is merged into stdout, so a traceback appears in place,
        # under the header of the file that raised it
        result = subprocess.run([sys.executable, str(path)], cwd=ROOT, stderr=subprocess.STDOUT)
        elapsed = time.perf_counter() - start
        if result.returncode == 0:
            print(f"--- {path.name}: done in {elapsed:.1f} s", flush=True)
        else:
            print(f"--- {path.name}: FAILED with exit code {result.returncode} after {elapsed:.1f} s",
                  flush=True)
            failed.append(path.name)
    print()
    if failed:
        print(f"{len(failed)} of {len(files)} benchmark file(s) failed: {', '.join(failed)}")
        return 1
    print(f"all {len(files)} benchmark file(s) ran")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

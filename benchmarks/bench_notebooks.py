"""How long the course takes to run: nbval over the masters, and each notebook alone.

Prints the wall time of one nbval run over every master (what CI pays), and
each master's own top-to-bottom execution time with nbclient (what a student
on Binder's single CPU waits for), next to a bare kernel start for scale.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from lecture5 import course  # noqa: E402


def main() -> None:
    masters = course.masters()
    if not masters:
        print("no masters yet")
        return
    empty = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("1")])
    t0 = time.perf_counter()
    NotebookClient(empty, kernel_name="python3").execute()
    kernel = time.perf_counter() - t0
    print(f"bare kernel start + one cell: {kernel:.2f} s")
    for path in masters:
        nb = nbformat.read(path, as_version=4)
        t0 = time.perf_counter()
        NotebookClient(nb, kernel_name="python3", timeout=120,
                       resources={"metadata": {"path": str(path.parent)}}).execute()
        elapsed = time.perf_counter() - t0
        print(f"{path.stem:24s} runs top to bottom in {elapsed:5.2f} s ({elapsed / kernel:4.1f}x a bare kernel)")
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--nbval-lax",
                           "-o", "addopts=", *map(str, masters)], cwd=ROOT, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    last = proc.stdout.strip().splitlines()[-1] if proc.stdout.strip() else proc.stderr[-200:]
    print(f"nbval over {len(masters)} masters: {elapsed:.1f} s ({last})")


if __name__ == "__main__":
    main()

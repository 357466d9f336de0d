"""matplotlib's font list, built once for every sandboxed kernel of a batch (lecture5.grading.sandbox).

matplotlib scans the system's fonts the first time it is imported with an empty ``MPLCONFIGDIR``
and keeps what it found in ``fontlist-v*.json`` there. Every sandboxed kernel starts with a fresh
``/tmp``, so every kernel did that scan again. The grader now builds the file once, when it writes
the kernel spec, and the launcher copies it into each kernel's own matplotlib folder: a kernel's
start, pyplot and first figure take about 0.23 s less of its CPU, 1.22 s → 0.99 s
(``python3 run.py bench kernels``, side by side).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

__all__ = ["build_font_list"]


def build_font_list(folder: Path, path: str) -> Path | None:
    """matplotlib's font list (``fontlist-v*.json``) written into ``folder`` by this interpreter, in an
    environment like the kernel's (``HOME`` empty, ``PATH`` its ``path``): the fonts of the system
    folders, which the sandbox binds, and matplotlib's own. ``None`` if none was written; each kernel
    then builds its own, as it always did.
    """
    folder = Path(folder)
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    with tempfile.TemporaryDirectory(prefix="l5-home-") as home:
        env = {"PATH": path, "HOME": home, "MPLCONFIGDIR": str(folder), "MPLBACKEND": "Agg", "LANG": "C.UTF-8",
               "PYTHONNOUSERSITE": "1"}
        try:
            subprocess.run([sys.executable, "-c", "import matplotlib.font_manager"], env=env, cwd=home,
                           capture_output=True, timeout=300, check=False)
        except (OSError, subprocess.TimeoutExpired):
            return None
    found = sorted(folder.glob("fontlist-*.json"))
    return found[-1] if found else None

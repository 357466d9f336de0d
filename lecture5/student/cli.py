"""``python3 run.py handin [FOLDER] [--name LOGIN]``: the hand-in from a terminal.

The same as ``l5.handin(FOLDER, name=LOGIN)`` (:func:`lecture5.student.pack.handin`); the
folder defaults to the course's ``notebooks/``. Exit code 0 when the zip is written, 2 when
the folder, the name or the chapters are wrong (the message says which).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .manifest import NOTEBOOKS
from .pack import handin

__all__ = ["parser", "main"]


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python3 run.py handin",
                                description="Run your notebooks' self-checks, show your progress, "
                                            "and pack them into lecture5-handin-<name>.zip.")
    p.add_argument("folder", nargs="?", type=Path, default=NOTEBOOKS,
                   help="the folder of your chapter notebooks (default: notebooks/ of the course)")
    p.add_argument("--name", help="your LMS login (it names the zip; default: your user name)")
    p.add_argument("--timeout", type=float, default=60, help="seconds per cell (default 60)")
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        handin(args.folder, args.name, timeout=args.timeout)
    except (ValueError, FileNotFoundError) as exc:
        print(exc, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Shared test set-up: the venv's bin/ on PATH (nbgrader runs alembic), headless matplotlib."""

import os
import sys
from pathlib import Path

os.environ["PATH"] = str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", "")
os.environ.setdefault("MPLBACKEND", "Agg")

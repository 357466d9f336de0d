"""Is this Python ready to grade? The modules the grader needs, and the command that brings them.

Checked before anything else runs (:func:`lecture5.grading.cli.main`): a missing module
stops the grader with exit code 4 and one line, never with a traceback half-way.
"""

from __future__ import annotations

import compileall
import importlib.util
import os
import stat
import sys
from pathlib import Path

__all__ = ["NEEDED_MODULES", "missing_modules", "install_command", "readable_bytecode"]

#: What the grader and its workers import, all brought by the ``course`` extra.
NEEDED_MODULES = ("nbgrader", "nbconvert", "nbclient", "nbformat", "traitlets", "jupyter_client",
                  "ipykernel", "sqlalchemy", "tqdm", "copydetect")

_REPO = Path(__file__).resolve().parents[2]


def _absent(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is None
    except (ImportError, ValueError):
        return True


def missing_modules(db_url: str | None = None) -> list[str]:
    """The modules the grader needs that cannot be imported here (cheap: nothing is imported).

    Examples
    --------
    >>> missing_modules()
    []
    """
    missing = [m for m in NEEDED_MODULES if _absent(m)]
    if db_url and db_url.startswith("postgres") and _absent("psycopg") and _absent("psycopg2"):
        missing.append("psycopg2")
    return missing


def install_command(missing: list[str], repo: Path = _REPO) -> str:
    """The pip command that brings ``missing``: the course extra from this checkout, with its pins.

    Examples
    --------
    >>> install_command(["psycopg2"]).split()[-3:]
    ['pip', 'install', 'psycopg2-binary']
    """
    parts = [sys.executable, "-m", "pip", "install"]
    if set(missing) - {"psycopg2"}:
        if (repo / "pyproject.toml").exists():
            if (repo / "constraints.txt").exists():
                parts += ["-c", str(repo / "constraints.txt")]
            parts += ["-e", f"'{repo}[course]'"]
        else:
            parts.append("'lecture5[course]'")
    if "psycopg2" in missing:
        parts.append("psycopg2-binary")
    return " ".join(parts)


def readable_bytecode(package: Path = _REPO / "lecture5") -> int:
    """Bytecode of ``package`` that every user may read, written before the grader's ``umask 077``.

    A module's bytecode is written by the first import that finds it stale, with the source's mode
    cut by the umask of that moment. Under the grader's umask it is 0600, which the sandbox's
    unprivileged kernels cannot read (nor replace: the library is mounted read-only), so every
    kernel would compile the library's modules again as it starts. So the grader compiles what is
    stale first, and makes the bytecode it owns as readable as its source; returns how many files it
    made readable. Nothing here fails the run: a folder it may not write stays as it is.
    """
    compileall.compile_dir(str(package), quiet=2)
    fixed = 0
    for pyc in package.rglob("__pycache__/*.pyc"):
        try:
            source = Path(importlib.util.source_from_cache(str(pyc)))
            want = stat.S_IMODE(source.stat().st_mode) & 0o644
            have = stat.S_IMODE(pyc.stat().st_mode)
            if have & want != want:
                os.chmod(pyc, have | want)
                fixed += 1
        except (OSError, ValueError):   # ValueError: a file name that is no interpreter's bytecode
            continue
    return fixed

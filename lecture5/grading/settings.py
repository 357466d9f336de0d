"""The grading settings of one run: typed, frozen, each default written once.

:class:`GradingSettings` is built from the parsed command line
(:meth:`GradingSettings.from_args`), handed to every worker process (it pickles), and
hashed into each student's fingerprint (:meth:`GradingSettings.grading_hash`): a change
of any setting that can change a grade grades everyone again.

Examples
--------
>>> s = GradingSettings(timeout=5)
>>> s.notebook_budget, s.max_output_bytes == 2 * 1024**2, s.sandbox
(300, True, True)
>>> parse_size("2G") == 2 * 1024**3, parse_size("512k"), format_size(2 * 1024**2)
(True, 524288, '2M')
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.util
import json
from dataclasses import dataclass
from pathlib import Path

__all__ = ["GRADER_VERSION", "GradingSettings", "parse_size", "format_size", "normalize_db_url"]

#: Part of every fingerprint: a new value grades everyone again.
GRADER_VERSION = "1"

_UNITS = {"k": 1024, "m": 1024**2, "g": 1024**3}


def parse_size(text) -> int:
    """Bytes of ``2G``, ``512k``, ``2MiB`` or a plain number (an int is returned as it is)."""
    if isinstance(text, int):
        return text
    text = str(text).strip().lower().rstrip("ib")
    try:
        if text and text[-1] in _UNITS:
            return int(float(text[:-1]) * _UNITS[text[-1]])
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a size such as 2G, 512M or 4096, not {text!r}") from None


def format_size(n: int) -> str:
    """The shortest of ``parse_size``'s spellings that gives ``n`` back: ``2G``, ``2M``, ``100``."""
    for unit in ("g", "m", "k"):
        if n and n % _UNITS[unit] == 0:
            return f"{n // _UNITS[unit]}{unit.upper()}"
    return str(n)


@dataclass(frozen=True)
class GradingSettings:
    """What grades a notebook besides the files: limits, the sandbox, where the run writes.

    Parameters
    ----------
    timeout : seconds per cell; None keeps the course's ``Execute.timeout``
    notebook_budget : seconds one notebook may run in total
    max_output_bytes : output bytes kept per cell
    memory_bytes : memory cap of each sandboxed kernel
    nproc : process/thread cap of each sandboxed kernel
    sandbox : run student code in the sandbox (``--no-sandbox`` turns it off)
    out : the run's output folder (OUT); the workers write feedback and logs there
    bin_dir : the folder of the grader's interpreter, put first on the workers' PATH
    """

    timeout: int | None = None
    notebook_budget: int = 300
    max_output_bytes: int = 2 * 1024**2
    memory_bytes: int = 2 * 1024**3
    nproc: int = 128
    sandbox: bool = True
    out: Path | None = None
    bin_dir: str | None = None

    @classmethod
    def from_args(cls, args: argparse.Namespace, out: Path, bin_dir: str) -> "GradingSettings":
        """The settings of ``lecture5-grade``'s parsed options (see :func:`~lecture5.grading.cli.parse_args`)."""
        return cls(timeout=args.timeout, notebook_budget=args.notebook_budget,
                   max_output_bytes=parse_size(args.max_output), memory_bytes=parse_size(args.memory),
                   nproc=args.nproc, sandbox=not args.no_sandbox, out=Path(out), bin_dir=bin_dir)

    @property
    def kernel_data_dir(self) -> Path:
        """``OUT/kernels``: the Jupyter data folder that holds the sandbox kernel spec."""
        return self.out / "kernels"

    @property
    def feedback_dir(self) -> Path:
        return self.out / "feedback"

    @property
    def log_dir(self) -> Path:
        return self.out / "logs"

    def grading_hash(self, masters_hash: str) -> str:
        """Of everything besides a student's files that makes a grade: a change grades everyone again.

        The same list, in the same order, that the grader has always hashed (so that an OUT
        graded by an earlier layout of this package is resumed, not regraded); folders are
        not in it.

        Examples
        --------
        >>> GradingSettings().grading_hash("m") == GradingSettings(out=Path("/x")).grading_hash("m")
        True
        >>> GradingSettings().grading_hash("m") == GradingSettings(nproc=64).grading_hash("m")
        False
        """
        return hashlib.sha256(json.dumps(
            [GRADER_VERSION, masters_hash, self.timeout, self.notebook_budget, self.max_output_bytes,
             self.sandbox, self.memory_bytes, self.nproc], sort_keys=True).encode()).hexdigest()


def normalize_db_url(url: str | None) -> str | None:
    """``postgresql://…`` with the driver that is installed (SQLAlchemy 2.1 defaults to psycopg 3).

    Examples
    --------
    >>> normalize_db_url("sqlite:///gb.db"), normalize_db_url(None)
    ('sqlite:///gb.db', None)
    """
    if not url:
        return url
    for prefix in ("postgresql://", "postgres://"):
        if url.startswith(prefix) and importlib.util.find_spec("psycopg") is None \
                and importlib.util.find_spec("psycopg2") is not None:
            return "postgresql+psycopg2://" + url[len(prefix):]
    return url

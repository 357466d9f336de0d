"""The one naming rule: how a student's name is written into file and folder names.

The hand-in names its zip by it, and the grader names its students' folders by it (and
reads a hand-in zip's ``<name>`` back with :func:`handin_student`).
"""

from __future__ import annotations

import re
import unicodedata
from pathlib import Path

__all__ = ["ZIP_PREFIX", "safe_name", "zip_name", "handin_student"]

#: The hand-in zip is ``lecture5-handin-<name>.zip``; the grader reads ``<name>`` back.
ZIP_PREFIX = "lecture5-handin-"
_ZIP_NAME = re.compile(rf"^{re.escape(ZIP_PREFIX)}(?P<student>.+)\.zip$", re.IGNORECASE)
_UNSAFE = re.compile(r"[^A-Za-z0-9._@+-]+")


def safe_name(raw: str) -> str:
    """A student's name or id as the course writes it into file and folder names: accents
    dropped (ë → e), other characters than ASCII letters, digits and ``._@+-`` turned into
    ``-``; the grader names students by the same rule.

    Examples
    --------
    >>> safe_name(" Zoë O'Brien "), safe_name("Doe, Jane"), safe_name("bob.smith@uni")
    ('Zoe-O-Brien', 'Doe-Jane', 'bob.smith@uni')
    >>> safe_name("  ")
    ''
    """
    plain = "".join(c for c in unicodedata.normalize("NFKD", str(raw)) if not unicodedata.combining(c))
    return _UNSAFE.sub("-", plain.strip()).strip("-.")


def zip_name(name: str) -> str:
    """The hand-in file name for ``name``, written by :func:`safe_name`.

    Examples
    --------
    >>> zip_name("jdoe")
    'lecture5-handin-jdoe.zip'
    >>> zip_name(" Zoë O'Brien ")
    'lecture5-handin-Zoe-O-Brien.zip'
    >>> zip_name("  ")
    Traceback (most recent call last):
    ...
    ValueError: a hand-in name needs at least one letter or digit, got '  '
    """
    safe = safe_name(name)
    if not safe:
        raise ValueError(f"a hand-in name needs at least one letter or digit, got {name!r}")
    return f"{ZIP_PREFIX}{safe}.zip"


def handin_student(filename: str) -> str | None:
    """The ``<name>`` of a ``lecture5-handin-<name>.zip`` file name (any folder), else None.

    >>> handin_student("downloads/lecture5-handin-jdoe.zip"), handin_student("notes.zip")
    ('jdoe', None)
    """
    m = _ZIP_NAME.match(Path(filename).name)
    return m["student"] if m else None

"""Two locks: one run per OUT folder (a file lock), one course set-up per shared gradebook.

:class:`RunLock` holds ``OUT/.lock`` for the whole run: a second ``lecture5-grade`` on the
same OUT stops at once with a message. :class:`DbSetupLock` is a PostgreSQL advisory lock:
shards that share one gradebook build their course (and the results table) one at a time.
"""

from __future__ import annotations

import fcntl
from pathlib import Path

__all__ = ["RunLock", "DbSetupLock", "ADVISORY_LOCK_ID"]

#: The key of the PostgreSQL advisory lock every lecture5-grade shard takes for its set-up.
ADVISORY_LOCK_ID = 550501


class RunLock:
    """An exclusive, non-blocking ``flock`` on ``path``; :class:`SystemExit` if another run holds it."""

    def __init__(self, path: Path):
        path.parent.mkdir(parents=True, exist_ok=True)
        self.fh = open(path, "w")

    def __enter__(self) -> "RunLock":
        try:
            fcntl.flock(self.fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self.fh.close()
            raise SystemExit(f"lecture5-grade: another run is using {self.fh.name}; wait for it")
        return self

    def __exit__(self, *exc) -> None:
        fcntl.flock(self.fh, fcntl.LOCK_UN)
        self.fh.close()


class DbSetupLock:
    """Serialize course set-up across processes/machines sharing one PostgreSQL gradebook.

    With any other URL (SQLite, none) it does nothing: each run has its own gradebook.
    """

    def __init__(self, url: str | None):
        self.url = url if url and url.startswith("postgresql") else None

    def __enter__(self) -> "DbSetupLock":
        if self.url:
            # SQLAlchemy only here: the lock is for PostgreSQL gradebooks, and importing it
            # costs every other run (and the missing-module check) nothing
            import sqlalchemy as sa

            self.engine = sa.create_engine(self.url)
            self.conn = self.engine.connect()
            self.conn.execute(sa.text(f"SELECT pg_advisory_lock({ADVISORY_LOCK_ID})"))
        return self

    def __exit__(self, *exc) -> None:
        if self.url:
            import sqlalchemy as sa

            self.conn.execute(sa.text(f"SELECT pg_advisory_unlock({ADVISORY_LOCK_ID})"))
            self.conn.close()
            self.engine.dispose()

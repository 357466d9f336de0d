"""The locks (lecture5.grading.locks): one run per OUT; the PostgreSQL set-up lock is a no-op elsewhere."""

from __future__ import annotations

import subprocess
import sys

import pytest

from lecture5.grading.locks import DbSetupLock, RunLock

HOLD = """import sys, time
from pathlib import Path
from lecture5.grading.locks import RunLock
with RunLock(Path(sys.argv[1])):
    print("held", flush=True)
    sys.stdin.readline()
"""


def test_a_second_run_on_the_same_out_stops_with_a_message(tmp_path):
    lock = tmp_path / "out" / ".lock"
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(lock)], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(SystemExit, match="another run is using .*\\.lock; wait for it"):
            with RunLock(lock):
                pass
    finally:
        holder.communicate("\n", timeout=30)
    with RunLock(lock):  # released with the other process: this run may go
        pass


def test_the_lock_is_released_on_exit_and_makes_its_folder(tmp_path):
    lock = tmp_path / "new" / "out" / ".lock"
    with RunLock(lock):
        assert lock.exists()
    with RunLock(lock):  # the same process again, after the first one let go
        pass


@pytest.mark.parametrize("url", [None, "", "sqlite:///gb.db", "mysql://db/x"])
def test_the_setup_lock_is_only_for_postgresql(url):
    lock = DbSetupLock(url)
    assert lock.url is None
    with lock:  # touches no database (there is none)
        pass
    assert DbSetupLock("postgresql://grader@db/lecture5").url == "postgresql://grader@db/lecture5"

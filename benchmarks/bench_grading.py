"""Benchmark of ``lecture5-grade``: its cost per submission against the floor, and 1 vs 2 workers.

The floor is bare nbclient: start a kernel, run the same notebooks, stop it — no
nbgrader, no sandbox. Measured side by side in one run, on the same submissions:

* bare nbclient, seconds per submission;
* ``lecture5-grade`` seconds per submission, in-worker (nbgrader + sandbox + feedback) and
  end to end (including course set-up, the sandbox probe and worker start-up);
* the ratio grader / floor;
* throughput (students per minute) with ``--workers 1`` and ``--workers 2``.

Uses the real masters in autograder/source/lecture5/ when there are any (each
"submission" is the master itself, which is a complete answer), else the two small
test masters of tests/grading/grading_fixtures.py. ``--students N`` sets the batch size.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # a script's sys.path holds benchmarks/, not the root: `tests.…` lives there
BIN = Path(sys.executable).parent

from lecture5 import course as _course_pipeline  # noqa: E402
from lecture5.notebook import ASSIGNMENT  # noqa: E402


def _course(tmp: Path) -> tuple[Path, list[Path], str]:
    real = _course_pipeline.masters()
    if real:
        course = _course_pipeline.scratch_course(tmp, real)
        return course, sorted((course / "source" / ASSIGNMENT).glob("*.ipynb")), f"{len(real)} real masters"
    from tests.grading import grading_fixtures as F

    course = F.make_course(tmp)
    return course, sorted((course / "source" / ASSIGNMENT).glob("*.ipynb")), "2 small test masters"


def _bare(notebooks: list[Path], n: int) -> float:
    """Seconds per submission with bare nbclient (kernel start + run + stop per notebook)."""
    import nbformat
    from nbclient import NotebookClient

    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 2)  # the kernels' start-up chatter
    try:
        start = time.perf_counter()
        for _ in range(n):
            for path in notebooks:
                nb = nbformat.read(path, as_version=4)
                NotebookClient(nb, timeout=60, kernel_name="python3", allow_errors=True,
                               resources={"metadata": {"path": str(path.parent)}}).execute()
        return (time.perf_counter() - start) / n
    finally:
        os.dup2(saved, 2)
        os.close(devnull)
        os.close(saved)


def _grade(course: Path, subs: Path, out: Path, workers: int, sandbox: bool) -> tuple[float, float]:
    cmd = [str(BIN / "lecture5-grade"), str(subs), "--out", str(out), "--course", str(course),
           "--workers", str(workers), "--no-progress"] + ([] if sandbox else ["--no-sandbox"])
    env = dict(os.environ, PATH=str(BIN) + os.pathsep + os.environ.get("PATH", ""))
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise SystemExit(f"lecture5-grade failed:\n{proc.stdout}\n{proc.stderr}")
    records = [json.loads(p.read_text()) for p in (out / "state").glob("*.json")]
    # (a master as a submission is "graded-with-problems": its test cells carry the hidden tests)
    bad = [r["student"] for r in records if r["status"] not in ("graded", "graded-with-problems")]
    if bad:
        print(f"warning: not cleanly graded: {bad}")
    return wall, sum(r["seconds"] for r in records) / len(records)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--students", type=int, default=4)
    args = ap.parse_args(argv)
    os.environ["PATH"] = str(BIN) + os.pathsep + os.environ.get("PATH", "")
    with tempfile.TemporaryDirectory(prefix="bench-grading-") as tmpdir:
        tmp = Path(tmpdir)
        course, masters, what = _course(tmp)
        subs = tmp / "subs"
        for i in range(args.students):
            folder = subs / f"student{i:03d}"
            folder.mkdir(parents=True)
            for m in masters:
                shutil.copy(m, folder / m.name)
        n = args.students
        print(f"bench_grading: {n} submissions of {len(masters)} notebooks ({what}), "
              f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at start")
        bare = _bare(masters, min(n, 3))
        print(f"bare nbclient (floor): {bare:.2f} s per submission")
        wall1, inner1 = _grade(course, subs, tmp / "out-w1", 1, sandbox=True)
        print(f"lecture5-grade --workers 1: {inner1:.2f} s per submission in-worker, "
              f"{wall1 / n:.2f} s end to end ({wall1:.1f} s total)")
        print(f"ratio grader/floor (in-worker): {inner1 / bare:.2f}x; end to end: {wall1 / n / bare:.2f}x")
        walln, innern = _grade(course, subs, tmp / "out-nosandbox", 1, sandbox=False)
        print(f"lecture5-grade --workers 1 --no-sandbox: {innern:.2f} s per submission in-worker "
              f"(sandbox costs {inner1 - innern:+.2f} s per submission)")
        wall2, inner2 = _grade(course, subs, tmp / "out-w2", 2, sandbox=True)
        print(f"lecture5-grade --workers 2: {inner2:.2f} s per submission in-worker, "
              f"{wall2:.1f} s total")
        print(f"throughput: {60 * n / wall1:.1f} students/min at 1 worker, "
              f"{60 * n / wall2:.1f} at 2 workers (speed-up {wall1 / wall2:.2f}x)")
        print(f"load average {os.getloadavg()[0]:.1f} at the end (other work on the machine skews "
              "every figure above)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

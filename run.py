#!/usr/bin/env python3
"""One entry point for the course's chores; needs nothing but python3.

    python3 run.py lab        set everything up, open the course in JupyterLab at notebooks/
    python3 run.py test       set everything up, run the whole test suite (on every core)
    python3 run.py test --quick   the same without the browser, Binder and batch-grading tiers
    python3 run.py bench      print the benchmark figures
    python3 run.py student    regenerate notebooks/ from the masters
    python3 run.py check      fail if notebooks/ is stale or leaks solutions
    python3 run.py grade SUBMISSIONS --out OUT [...]   grade a batch (TA)
    python3 run.py handin [FOLDER] [--name NAME]      check your notebooks, pack the hand-in zip
    python3 run.py solutions [OUT]   solution notebooks without hidden tests (default build/solutions)
    python3 run.py publish DIR       write the student copy (no masters) into a new folder

Every command first makes sure the project's own virtual environment `.venv/`
exists and holds the pinned versions of `constraints.txt`. The install is
skipped when neither `pyproject.toml` nor `constraints.txt` changed since the
last one, so a rerun installs nothing.

In the student copy (`run.py publish`: no masters in autograder/source/), the
environment is the students' one, `binder/requirements.txt`: the same pins as
Binder, without nbgrader (no Nbgrader menu, Validate button or Create Assignment
panel); only `lab` and `handin` are there.
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / "bin"
STAMP = VENV / ".installed"
PINNED = ("pyproject.toml", "constraints.txt", "binder/requirements.txt")
#: What only the course's own repository can do (the student copy has no masters).
STAFF_COMMANDS = {"test", "bench", "student", "check", "grade", "solutions", "publish"}


def student_copy(root: Path = ROOT) -> bool:
    """The student copy has no masters (``autograder/source/``)."""
    return not (root / "autograder" / "source").is_dir()


def install_args(root: Path = ROOT) -> list[str]:
    """pip's arguments: the students' pins (binder/, no nbgrader) in the student copy, else
    the course and test extras for TAs and developers."""
    if student_copy(root):
        return ["-r", "binder/requirements.txt"]
    return ["-c", "constraints.txt", "-e", ".[course,test]"]


def workers(cores: int | None = None) -> int:
    """pytest-xdist workers: one per core and half as many again. About a quarter of the suite's
    time waits, not computes (kernels starting, sandboxed cells running out their timeouts, the
    browser), so with one worker per core a quarter of the CPU stood idle (measured: 35 CPU-minutes
    in a 24-minute run on two cores). Four workers on two cores were no faster: 19 min 7 s, against
    15 min 36 s and 19 min 14 s in two runs of three, on fresh clones (this machine's noise is that
    large); measured again on 2026-12-24, 16 min 15 s with four against 13 min 56 s and 13 min 42 s
    with three (and 3 CPU-minutes more; an install of 2 minutes shared its start)."""
    if cores is None:
        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    return cores + cores // 2


def parallel(args: list[str]) -> list[str]:
    """pytest-xdist on every core (:func:`workers`), heavy modules kept whole on one worker
    (tests/conftest.py), unless the arguments choose (``-n 0`` runs in one process)."""
    if any(a in ("-n", "--numprocesses", "--dist", "no:xdist", "-pno:xdist")
           or a.startswith(("-n", "--numprocesses=", "--dist=")) for a in args):
        return []
    return ["-n", str(workers()), "--dist", "loadgroup", "--no-loadscope-reorder"]


def _fingerprint() -> str:
    digest = hashlib.sha256()
    for name in PINNED:
        if (ROOT / name).exists():
            digest.update(name.encode() + b"\0" + (ROOT / name).read_bytes())
    digest.update(" ".join(install_args()).encode())
    return digest.hexdigest()


def uv_pin(root: Path = ROOT) -> str | None:
    """``uv==X`` as ``constraints.txt`` pins it, or None (no such file or line)."""
    path = root / "constraints.txt"
    lines = path.read_text(encoding="utf-8").splitlines() if path.exists() else []
    return next((ln.strip() for ln in lines if ln.strip().startswith("uv==")), None)


#: pip's settings that name where packages come from, and uv's options for them.
_SOURCES = {"index-url": "--index-url", "extra-index-url": "--extra-index-url", "find-links": "--find-links"}
#: pip's order of precedence among its configuration scopes, strongest first.
_SCOPES = (":env:", "site", "user", "global")


def pip_sources(config_list: str) -> tuple[list[str], dict]:
    """uv's options and environment for the package sources pip is configured with.

    ``config_list`` is what ``pip config list`` prints (``scope.name='value'``, environment
    variables as the scope ``:env:``). uv reads neither pip.conf nor ``PIP_*``; so pip's index,
    extra indexes, find-links folders and certificate bundle are handed over, the index from the
    strongest scope, as pip takes it, and every index's versions are weighed together, as pip
    weighs them (uv's default takes a package from the first index that has it).
    """
    found: dict[str, dict[str, str]] = {}
    for line in config_list.splitlines():
        key, sep, value = line.partition("=")
        scope, _, name = key.rpartition(".")
        if sep and scope in _SCOPES:
            found.setdefault(name, {})[scope] = value.strip().strip("'\"")
    def strongest(name):
        return next((found[name][sc] for sc in _SCOPES if sc in found.get(name, {})), None)
    args = []
    for name, flag in _SOURCES.items():
        values = [strongest(name)] if name == "index-url" else list(found.get(name, {}).values())
        for value in values:
            for item in (value or "").split():
                if item not in args[1::2] or name == "index-url":
                    args += [flag, item]
    env = {"SSL_CERT_FILE": strongest("cert")} if strongest("cert") else {}
    return (args + ["--index-strategy", "unsafe-best-match"] if args else []), env


def install(args: list[str]) -> None:
    """``pip install args`` into `.venv`, done by the pinned uv: the same packages, the same versions
    (``pip freeze`` of the two environments is the same but for uv itself), in about 30 s on a fresh
    clone with cold caches instead of pip's minute. uv is given pip's package sources
    (:func:`pip_sources`); where it still cannot install, pip does it. Bytecode is compiled as pip
    compiles it, so no sandboxed grading kernel (which cannot write to `.venv`) compiles at every start."""
    py = str(BIN / "python")
    pip = [py, "-m", "pip", "install", "--quiet", "--disable-pip-version-check"]
    pin = uv_pin()
    if pin is not None:
        try:
            subprocess.run(pip + [pin], cwd=ROOT, check=True)
            config = subprocess.run([py, "-m", "pip", "config", "list"], cwd=ROOT, capture_output=True, text=True)
            sources, env = pip_sources(config.stdout)
            subprocess.run([str(BIN / "uv"), "pip", "install", "--quiet", "--python", py, "--compile-bytecode",
                            *sources, *args], cwd=ROOT, check=True, env={**os.environ, **env})
            return
        except (OSError, subprocess.CalledProcessError) as exc:
            print(f"uv could not install the environment ({exc}); installing with pip instead (about a "
                  "minute) ...", flush=True)
    subprocess.run(pip + args, cwd=ROOT, check=True)


def ensure_venv() -> None:
    """Create `.venv` and install the pinned environment into it, unless it is current."""
    if not (BIN / "python").exists():
        print("creating the virtual environment .venv/ ...", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
    wanted = _fingerprint()
    if STAMP.exists() and STAMP.read_text().strip() == wanted:
        return
    print("installing the pinned environment into .venv/ ...", flush=True)
    install(install_args())
    STAMP.write_text(wanted + "\n")


def _env() -> dict:
    env = dict(os.environ)
    env["PATH"] = str(BIN) + os.pathsep + env.get("PATH", "")
    env.pop("PYTHONPATH", None)
    return env


def start_binder_build(rest: list[str]) -> subprocess.Popen | None:
    """For a whole ``test`` run (no arguments): start building the Binder environment now, in the
    background. Its browser and Binder tiers need it, and its ``pip install`` (about 100 s) then
    runs beside the install of ``.venv/`` and of the Debian packages instead of inside the first
    browser test. The tests' ``ensure_env`` waits for it on its file lock and reuses it; had it
    failed, they build again and show the log. Its output: ``build/binder-env-prebuild.log``."""
    script = ROOT / "scripts" / "build_binder_env.py"
    if rest or not script.exists():
        return None
    log = ROOT / "build" / "binder-env-prebuild.log"
    log.parent.mkdir(exist_ok=True)
    with open(log, "w", encoding="utf-8") as fh:
        return subprocess.Popen([sys.executable, str(script), "build"], cwd=ROOT, stdout=fh,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True)


def _run(cmd, env=None, **kw) -> int:
    return subprocess.run([str(c) for c in cmd], cwd=ROOT, env=_env() if env is None else env, **kw).returncode


def main(argv: list[str]) -> int:
    if not argv or argv[0] in ("-h", "--help", "help"):
        print(__doc__)
        return 0
    command, rest = argv[0], argv[1:]
    known = {"lab", "test", "bench", "student", "check", "grade", "setup", "handin", "solutions", "publish"}
    if command not in known:
        print(f"unknown command {command!r}; expected one of {', '.join(sorted(known))}", file=sys.stderr)
        return 2
    if command in STAFF_COMMANDS and student_copy():
        print(f"`run.py {command}` needs the course's own repository (the masters); this is the "
              "student copy, which has `lab` and `handin`", file=sys.stderr)
        return 2
    prebuild = start_binder_build(rest) if command == "test" else None
    try:
        return _command(command, rest)
    finally:
        if prebuild is not None and prebuild.poll() is None:   # the tests stopped before they needed it
            os.killpg(prebuild.pid, signal.SIGTERM)   # its pip too: a session of its own
            prebuild.wait()


def _command(command: str, rest: list[str]) -> int:
    ensure_venv()
    if command == "setup":
        return 0
    if command == "lab":
        root_flag = ["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
        return _run([BIN / "jupyter", "lab", "--notebook-dir", ROOT / "notebooks", *root_flag, *rest])
    if command == "test":
        code = _run(["bash", "scripts/install-sysdeps.sh"])
        if code != 0:
            return code
        # Bytecode caches (in the ignored __pycache__/ folders) let every pytest worker reuse the
        # assertion-rewritten test modules instead of rewriting all of them: 4 s of each collection.
        env = _env()
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        return _run([BIN / "python", "-m", "pytest", *parallel(rest), *rest], env=env)
    if command == "bench":
        return _run([BIN / "python", "benchmarks/run.py", *rest])
    if command == "student":
        return _run([BIN / "python", "-m", "lecture5.course", "release", *rest])
    if command == "check":
        return _run([BIN / "python", "-m", "lecture5.course", "check", *rest])
    if command in ("solutions", "publish"):
        return _run([BIN / "python", "-m", "lecture5.course", command, *rest])
    if command == "handin":
        return _run([BIN / "python", "-m", "lecture5.student.cli", *rest])
    return _run([BIN / "lecture5-grade", *rest])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

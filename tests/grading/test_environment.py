"""``lecture5-grade`` in environments other than the repository's ``.venv``.

* a virtual environment under ``/tmp`` (where the sandbox mounts a fresh tmpfs) grades;
* an environment without a module the grader needs stops at once, with one line that
  names the modules and the command that installs them.
"""

from __future__ import annotations

import csv
import json
import os
import py_compile
import shutil
import stat
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

import pytest

from lecture5.grading.environment import readable_bytecode
from tests.grading import grading_fixtures as F

ROOT = Path(__file__).resolve().parents[2]


def _sandbox_available():
    return shutil.which("bwrap") and shutil.which("prlimit")


@pytest.fixture
def tmp_venv():
    """A venv in /tmp of the same base Python, seeing .venv's packages through a .pth file.

    Its interpreter, bin/ and site-packages are really under /tmp: the kernel spec the
    grader writes points there. Like any venv it has its own console scripts (alembic).
    """
    base = Path(tempfile.mkdtemp(prefix="l5-venv-", dir="/tmp"))
    venv = base / "venv"
    try:
        subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
        python = venv / "bin" / "python"
        purelib = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                                 check=True, capture_output=True, text=True).stdout.strip()
        Path(purelib, "lecture5-dev.pth").write_text(
            f"import site; site.addsitedir({sysconfig.get_path('purelib')!r})\n")
        alembic = venv / "bin" / "alembic"
        alembic.write_text(f"#!{python}\nimport sys\nfrom alembic.config import main\nsys.exit(main())\n")
        alembic.chmod(0o755)
        yield venv
    finally:
        shutil.rmtree(base, ignore_errors=True)


def test_grades_with_a_venv_under_tmp(tmp_venv, tmp_path):
    if not _sandbox_available():
        pytest.skip("bubblewrap/prlimit not installed (scripts/install-sysdeps.sh)")
    python = tmp_venv / "bin" / "python"
    where = subprocess.run([str(python), "-c", "import sys, lecture5.grading.cli; print(sys.prefix)"],
                           capture_output=True, text=True)
    assert where.returncode == 0 and where.stdout.strip() == str(tmp_venv), where.stderr
    course = F.make_course(tmp_path)
    released = F.release(course, tmp_path)
    subs = tmp_path / "subs"
    for student, nbs in {"good": {s: F.answered(released, s) for s in released},
                         "blank": released}.items():
        (subs / student).mkdir(parents=True)
        for stem, nb in nbs.items():
            (subs / student / f"{stem}.ipynb").write_bytes(F.dump(nb))
    out = tmp_path / "out"
    env = {"PATH": "/usr/sbin:/usr/bin:/sbin:/bin", "HOME": os.environ.get("HOME", "/root"), "LANG": "C.UTF-8"}
    proc = subprocess.run([str(python), "-m", "lecture5.grading.cli", str(subs), "--out", str(out),
                           "--course", str(course), "--workers", "1", "--timeout", "5", "--no-progress"],
                          capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600)
    assert "refusing" not in proc.stderr
    assert proc.returncode == 0, proc.stdout + proc.stderr
    spec = json.loads((out / "kernels" / "kernels" / "lecture5-sandbox" / "kernel.json").read_text())
    assert spec["argv"][0] == str(python)  # the kernel really runs the interpreter under /tmp
    with open(out / "grades.csv", newline="", encoding="utf-8") as fh:
        rows = {r["student"]: r for r in csv.DictReader(fh)}
    assert {s: (r["status"], r["score"]) for s, r in rows.items()} == \
        {"good": ("graded", "6"), "blank": ("graded", "0")}


def test_a_missing_module_stops_the_grader_with_one_line(tmp_path):
    # sys.modules[name] = None is how Python spells "not importable": import raises, find_spec says None
    code = ("import sys\nfor name in ('tqdm', 'sqlalchemy'):\n    sys.modules[name] = None\n"
            "from lecture5.grading.cli import main\nsys.exit(main(sys.argv[1:]))\n")
    subs = tmp_path / "subs"
    subs.mkdir()
    proc = subprocess.run([sys.executable, "-c", code, str(subs), "--out", str(tmp_path / "out")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 4, proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("lecture5-grade: missing Python modules: sqlalchemy, tqdm; install them with: ")
    assert f"{sys.executable} -m pip install -c {ROOT / 'constraints.txt'} -e '{ROOT}[course]'" in lines[0]
    assert not (tmp_path / "out").exists()  # nothing was done


def test_a_postgresql_gradebook_needs_its_driver(tmp_path):
    code = ("import sys\nfor name in ('psycopg', 'psycopg2'):\n    sys.modules[name] = None\n"
            "from lecture5.grading.cli import main\nsys.exit(main(sys.argv[1:]))\n")
    proc = subprocess.run([sys.executable, "-c", code, "--export-only", "--out", str(tmp_path / "out"),
                           "--db", "postgresql://grader@db/lecture5"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 4, proc.stdout + proc.stderr
    assert proc.stderr.strip() == ("lecture5-grade: missing Python modules: psycopg2; install them with: "
                                   f"{sys.executable} -m pip install psycopg2-binary")


# -- the check itself, in this process ------------------------------------------------------

def test_missing_modules_names_what_cannot_be_imported(monkeypatch):
    from lecture5.grading.environment import NEEDED_MODULES, missing_modules

    assert missing_modules() == [] and missing_modules("sqlite:///gb.db") == []
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "nbclient", None)
    assert missing_modules() == [m for m in NEEDED_MODULES if m in ("tqdm", "nbclient")]
    monkeypatch.setitem(sys.modules, "psycopg", None)
    monkeypatch.setitem(sys.modules, "psycopg2", None)
    assert missing_modules("postgresql://db/x")[-1] == "psycopg2"
    assert "psycopg2" not in missing_modules("sqlite:///gb.db")


def test_install_command_from_a_checkout_and_from_an_installed_package(tmp_path):
    from lecture5.grading.environment import install_command

    assert install_command(["tqdm"]) == \
        f"{sys.executable} -m pip install -c {ROOT / 'constraints.txt'} -e '{ROOT}[course]'"
    assert install_command(["tqdm", "psycopg2"], repo=tmp_path) == \
        f"{sys.executable} -m pip install 'lecture5[course]' psycopg2-binary"
    (tmp_path / "pyproject.toml").write_text("")
    assert install_command(["nbgrader"], repo=tmp_path) == f"{sys.executable} -m pip install -e '{tmp_path}[course]'"


def test_the_librarys_bytecode_is_readable_by_the_sandbox_whatever_the_umask(tmp_path):
    """Bytecode written under the grader's umask 077 is 0600, which the sandbox's uid cannot read:
    readable_bytecode compiles what is stale and gives the bytecode its source's read bits, and leaves
    a private source's bytecode private."""
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    for name, mode in (("__init__.py", 0o644), ("a.py", 0o644), ("sub/__init__.py", 0o644), ("private.py", 0o600)):
        (pkg / name).write_text("X = 1\n")
        (pkg / name).chmod(mode)
    old = os.umask(0o077)
    try:
        py_compile.compile(str(pkg / "a.py"))   # an import under the grader's umask wrote this one
        mode_of = {}
        assert readable_bytecode(pkg) >= 1
        for pyc in pkg.rglob("*.pyc"):
            mode_of[pyc.name.split(".")[0], pyc.parent.parent.name] = stat.S_IMODE(pyc.stat().st_mode)
    finally:
        os.umask(old)
    assert mode_of == {("__init__", "pkg"): 0o644, ("a", "pkg"): 0o644, ("__init__", "sub"): 0o644,
                       ("private", "pkg"): 0o600}, mode_of
    assert readable_bytecode(pkg) == 0

"""The Binder environment: built from ``binder/`` alone, the way repo2docker builds it.

repo2docker ignores the root ``pyproject.toml`` and ``constraints.txt`` once
``binder/`` exists, so these tests check that ``binder/`` is self-contained
and pinned like the rest of the project, then build it in a fresh virtual
environment (cached by the hash of binder/ and the pins: see
``scripts/build_binder_env.py``) and look inside: no nbgrader, the widget
extension present, ``lecture5`` importable, the JupyterLab overrides in place.
The browser tests (``tests/browser/``) then run JupyterLab from that same env.
"""

from __future__ import annotations

import ast
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from scripts import build_binder_env as bb

ROOT = Path(__file__).resolve().parents[2]

BINDER = ROOT / "binder"
INSTRUCTOR_ONLY = ("nbgrader", "nbval", "pytest", "playwright", "hypothesis", "psycopg2", "alembic", "sqlalchemy")


def _requirements() -> list[str]:
    return [ln.strip() for ln in (BINDER / "requirements.txt").read_text().splitlines()
            if ln.strip() and not ln.strip().startswith("#")]


# ---------------------------------------------------------------- binder/ itself (fast)

def test_requirements_are_generated_from_the_pins():
    assert (BINDER / "requirements.txt").read_text() == bb.render_requirements(), (
        "binder/requirements.txt is stale: run .venv/bin/python scripts/build_binder_env.py generate")


def test_requirements_pin_every_package_exactly_as_constraints():
    pins = bb.read_constraints()
    lines = _requirements()
    assert lines[-1] == "-e .", "the course package must be installed last, with `-e .`"
    seen = set()
    for line in lines[:-1]:
        m = re.fullmatch(r"([A-Za-z0-9._-]+)==(\S+)", line)
        assert m, f"binder/requirements.txt: {line!r} is not an exact pin (and -r/-c would point outside binder/)"
        name = bb.canonical(m[1])
        assert name in pins and pins[name][1] == m[2], f"{line} differs from constraints.txt"
        seen.add(name)
    for must in ("jupyterlab", "ipykernel", "ipywidgets", "jupyterlab-widgets", "numpy", "matplotlib"):
        assert must in seen, f"{must} missing from binder/requirements.txt"
    for bad in INSTRUCTOR_ONLY:
        assert bb.canonical(bad) not in seen, f"{bad} must not be in the student environment"


def test_binder_scripts_are_runnable_and_self_contained():
    assert (BINDER / "runtime.txt").read_text().strip() == f"python-{sys.version_info[0]}.{sys.version_info[1]}", (
        "binder/runtime.txt must name the Python the pins were resolved for")
    start = (BINDER / "start").read_text()
    assert os.access(BINDER / "start", os.X_OK) and start.startswith("#!")
    assert start.rstrip().splitlines()[-1] == 'exec "$@"', "binder/start must end by exec-ing the server command"
    assert "OMP_NUM_THREADS=1" in start and "OPENBLAS_NUM_THREADS=1" in start
    post = (BINDER / "postBuild").read_text()
    assert os.access(BINDER / "postBuild", os.X_OK) and post.startswith("#!")
    assert not re.search(r"\b(pip|conda|mamba|npm)\b.*\binstall\b", post), "postBuild must not install anything"
    assert "nbgrader" not in post.lower()


def test_lecture5_imports_nothing_instructor_only():
    """``import lecture5`` (and its student-facing modules) must not need nbgrader."""
    tree = ast.parse((ROOT / "lecture5" / "__init__.py").read_text())
    top = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    top |= {n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module and not n.level}
    assert not top & set(INSTRUCTOR_ONLY), f"lecture5/__init__.py imports {top & set(INSTRUCTOR_ONLY)}"


# ---------------------------------------------------------------- the built environment

@pytest.fixture(scope="module")
def env():
    return bb.ensure_env(verbose=True)


def _run(env, *args, **kw):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, env=bb.env_vars(env / "venv"),
                          cwd=env / "repo", timeout=300, **kw)


def test_env_has_no_nbgrader(env):
    venv = env / "venv"
    probe = _run(env, venv / "bin" / "python", "-c",
                 "import importlib.util as u; print([m for m in ('nbgrader', 'nbval', 'pytest', 'playwright') "
                 "if u.find_spec(m)])")
    assert probe.returncode == 0, probe.stderr
    assert probe.stdout.strip() == "[]", f"instructor/test packages in the Binder env: {probe.stdout}"
    labext = _run(env, venv / "bin" / "jupyter", "labextension", "list")
    server = _run(env, venv / "bin" / "jupyter", "server", "extension", "list")
    assert "nbgrader" not in (labext.stdout + labext.stderr + server.stdout + server.stderr).lower()
    assert not list(venv.glob("share/jupyter/labextensions/nbgrader*"))


def test_env_has_the_widget_extension(env):
    listing = _run(env, env / "venv" / "bin" / "jupyter", "labextension", "list")
    text = listing.stdout + listing.stderr
    line = next((ln for ln in text.splitlines() if "@jupyter-widgets/jupyterlab-manager" in ln), "")
    assert line, f"the ipywidgets lab extension is missing:\n{text}"
    assert "enabled" in line and "OK" in line, f"the ipywidgets lab extension is not enabled and OK: {line}"


def test_env_versions_are_the_pins_and_consistent(env):
    freeze = _run(env, env / "venv" / "bin" / "python", "-m", "pip", "list", "--format=json",
                  "--disable-pip-version-check")
    installed = {bb.canonical(d["name"]): d["version"] for d in json.loads(freeze.stdout)}
    for line in _requirements()[:-1]:
        name, version = line.split("==")
        assert installed.get(bb.canonical(name)) == version, f"{name}: installed {installed.get(bb.canonical(name))}"
    check = _run(env, env / "venv" / "bin" / "python", "-m", "pip", "check", "--disable-pip-version-check")
    assert check.returncode == 0, check.stdout + check.stderr


def test_env_imports_lecture5_without_nbgrader(env):
    code = ("import sys, pkgutil, importlib, lecture5\n"
            "assert 'nbgrader' not in sys.modules\n"
            "bad = []\n"
            "for m in pkgutil.walk_packages(lecture5.__path__, 'lecture5.'):\n"
            "    if m.name.startswith(('lecture5.grading', 'lecture5.course')):\n"
            "        continue  # instructor side: needs nbgrader, not shipped to students' use\n"
            "    try:\n"
            "        importlib.import_module(m.name)\n"
            "    except Exception as e:\n"
            "        bad.append(f'{m.name}: {type(e).__name__}: {e}')\n"
            "assert not bad, bad\n"
            "print(lecture5.__file__)\n")
    probe = _run(env, env / "venv" / "bin" / "python", "-c", code)
    assert probe.returncode == 0, probe.stdout + probe.stderr
    assert probe.stdout.strip().startswith(str(env / "repo" / "lecture5")), probe.stdout


def test_env_resolves_every_import_of_the_student_notebooks(env):
    """Every module a student notebook imports is installed in the Binder env."""
    modules = set()
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for cell in json.loads(nb.read_text())["cells"]:
            if cell["cell_type"] != "code":
                continue
            src = "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]
            src = "\n".join(ln for ln in src.splitlines() if not ln.lstrip().startswith(("%", "!")))
            try:
                tree = ast.parse(src)
            except SyntaxError:
                continue
            for node in ast.walk(tree):
                if isinstance(node, ast.Import):
                    modules |= {a.name for a in node.names}
                elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                    modules.add(node.module)
    if not modules:
        pytest.skip("no student notebook yet")
    probe = _run(env, env / "venv" / "bin" / "python", "-c",
                 "import importlib.util as u, sys; print([m for m in sys.argv[1:] if u.find_spec(m) is None])",
                 *sorted(modules))
    assert probe.returncode == 0, probe.stderr
    assert probe.stdout.strip() == "[]", f"imported by notebooks/ but missing from the Binder env: {probe.stdout}"


def test_env_has_the_jupyterlab_overrides(env):
    overrides = env / "venv" / "share" / "jupyter" / "lab" / "settings" / "overrides.json"
    assert overrides.exists(), "binder/postBuild did not write the JupyterLab settings overrides"
    notification = json.loads(overrides.read_text())["@jupyterlab/apputils-extension:notification"]
    assert notification == {"checkForUpdates": False, "fetchNews": "false"}


def test_binder_copy_holds_no_solutions(env):
    """On Binder the file browser shows the repository: the masters must not be in it."""
    assert (ROOT / "autograder" / "source").exists()
    assert not (env / "repo" / "autograder" / "source").exists(), "binder/postBuild left the masters in place"
    assert (env / "repo" / "notebooks").is_dir() and (env / "repo" / "lecture5").is_dir()


def test_start_script_caps_threads(env):
    probe = _run(env, env / "repo" / "binder" / "start", env / "venv" / "bin" / "python", "-c",
                 "import os; print(os.environ['OMP_NUM_THREADS'], os.environ['OPENBLAS_NUM_THREADS'])")
    assert probe.returncode == 0 and probe.stdout.split() == ["1", "1"], probe.stdout + probe.stderr

"""The student copy (``run.py publish``) and the solutions (``run.py solutions``).

The copy is what students and the Binder badge get: it must hold no master, no solution and
no hidden test; repo2docker's own detection must find ``binder/``'s files and Python 3.11;
nbval must pass on its notebooks and still fail on a broken plain cell; and its ``run.py``
must install the students' pins, without nbgrader.
"""

from __future__ import annotations

import filecmp
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from lecture5 import course, notebook
from lecture5.student import manifest as chapter_manifest

BIN = Path(sys.executable).parent
MASTERS = course.masters()
pytestmark = pytest.mark.skipif(not MASTERS, reason="no master notebooks")


@pytest.fixture(scope="module")
def copy(tmp_path_factory):
    return course.publish(tmp_path_factory.mktemp("published") / "lecture5-students", verify=False)


def _answer_literals() -> set[str]:
    """Hand answers and quiz letters of the masters (``V_B = 1.0``, ``answer = "b"``)."""
    return {ln for m in MASTERS for ln in notebook.secret_lines(m, kinds=[notebook.SOLUTION])
            if re.match(r"^\w+\s*=\s*[-\d\"'(]", ln)}


def test_the_copy_holds_what_students_need_and_no_master(copy):
    assert sorted(p.name for p in copy.iterdir()) == sorted(
        ["notebooks", "lecture5", "binder", *[n for n in course.PUBLISHED_FILES if (course.ROOT / n).exists()]])
    assert not (copy / ".git").exists() and not (copy / "autograder").exists() and not (copy / "tests").exists()
    notebooks = sorted(p.relative_to(copy).as_posix() for p in copy.rglob("*.ipynb"))
    assert notebooks == [f"notebooks/{c['file']}" for c in chapter_manifest.chapters()]
    manifest = json.loads((copy / "lecture5" / "release.json").read_text())
    assert manifest["chapters"] == chapter_manifest.chapters()
    # the library is the repository's, file for file; publish adds only the chapter list
    repo_pkg = course.ROOT / "lecture5"
    for path in (copy / "lecture5").rglob("*"):
        if path.is_file() and path.name != "release.json":
            assert filecmp.cmp(path, repo_pkg / path.relative_to(copy / "lecture5"), shallow=False), path


def test_no_solution_or_hidden_test_line_anywhere_in_the_copy(copy):
    secret = {ln for m in MASTERS for ln in notebook.secret_lines(m)}
    markers = [m for pair in notebook.MARKERS.values() for m in pair]
    for path in (copy / "notebooks").glob("*.ipynb"):
        lines = {ln.strip() for c in notebook.cells(notebook.load(path)) for ln in c.source.splitlines()}
        assert not secret & lines, (path.name, sorted(secret & lines)[:3])
        assert not [m for m in markers if m in path.read_text(encoding="utf-8")], path.name
    manifest = (copy / "lecture5" / "release.json").read_text()
    assert not [ln for ln in secret if ln in manifest]
    answers = _answer_literals()
    assert answers, "the masters have hand answers and quiz letters"
    for path in copy.rglob("*"):
        if path.is_file():
            try:
                text = path.read_text(encoding="utf-8")
            except UnicodeDecodeError:
                continue
            found = {ln.strip() for ln in text.splitlines()} & answers
            if path.suffix == ".ipynb":
                found = {ln.strip() for c in notebook.cells(notebook.load(path))
                         for ln in c.source.splitlines()} & answers
            assert not found, (path, sorted(found)[:3])


def test_publish_never_writes_into_a_folder_that_holds_anything(tmp_path):
    (tmp_path / "mine.txt").write_text("a student's notes")
    with pytest.raises(SystemExit, match="exists and is not an empty folder"):
        course.publish(tmp_path, verify=False)
    assert [p.name for p in tmp_path.iterdir()] == ["mine.txt"]


def test_repo2docker_detects_binder_and_python_311(copy):
    r2d = BIN / "jupyter-repo2docker"
    if not r2d.exists():
        pytest.skip("jupyter-repo2docker is not installed (the test extra)")
    proc = subprocess.run([str(r2d), "--no-build", "--no-run", "--debug", str(copy)],
                          capture_output=True, text=True, timeout=300)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0, text[-2000:]
    assert "python=3.11" in text
    assert 'pip install --no-cache-dir -r "binder/requirements.txt"' in text
    assert "./binder/postBuild" in text and "binder/start" in text
    assert "environment.yml" not in text and "setup.py" not in text


def test_the_copys_notebooks_are_the_released_ones_byte_for_byte(copy):
    """So what tests/notebooks/test_notebooks.py proves of ``notebooks/`` (every cell that raises
    is a stub and carries nbval's ``raises-exception`` tag) holds for the copy's notebooks too."""
    for path in sorted((copy / "notebooks").glob("*.ipynb")):
        assert path.read_bytes() == (course.NOTEBOOKS / path.name).read_bytes(), path.name


def test_nbval_passes_on_the_copy_and_still_fails_on_a_broken_cell(copy, tmp_path):
    """nbval in the copy's own layout: on its first chapter and on its last (the hand-in, which reads
    the copy's chapter list); the other chapters are the same bytes as ``notebooks/`` (test above),
    each executed once per session there, and nbval's verdict on them follows from their tags."""
    args = [str(BIN / "python"), "-m", "pytest", "-q", "-p", "no:cacheprovider", "-o", "addopts=",
            "--nbval-lax"]
    ends = [f"notebooks/{MASTERS[0].name}", f"notebooks/{MASTERS[-1].name}"]
    # the copy's own pytest settings only: options or plugins from the caller's PYTEST_ADDOPTS
    # (a plugin of this repository's tests/, say) do not exist there
    env = {k: v for k, v in os.environ.items() if k != "PYTEST_ADDOPTS"}
    proc = subprocess.run(args + ends, cwd=copy, capture_output=True, text=True, timeout=900, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert re.search(r"\b(\d+) passed", proc.stdout) and " 0 passed" not in proc.stdout, proc.stdout[-500:]
    broken = tmp_path / "broken"
    broken.mkdir()
    nb = notebook.load(copy / "notebooks" / MASTERS[0].name)
    setup = next(c for c in notebook.cells(nb) if c.cell_type == "code" and "import lecture5" in c.source)
    setup.raw["source"] = setup.source.replace("import lecture5 as l5", "import lecture5_renamed as l5")
    notebook.write(nb, broken / MASTERS[0].name)
    proc = subprocess.run(args + [str(broken)], cwd=copy, capture_output=True, text=True, timeout=300, env=env)
    assert proc.returncode == 1 and "ModuleNotFoundError" in proc.stdout


def test_the_copys_run_py_installs_the_student_pins_without_nbgrader(copy):
    spec = importlib.util.spec_from_file_location("copy_run", copy / "run.py")
    run = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(run)
    assert run.student_copy() and run.install_args() == ["-r", "binder/requirements.txt"]
    pins = [ln.split("==")[0].lower() for ln in (copy / "binder" / "requirements.txt").read_text().splitlines()
            if ln and not ln.startswith("#")]
    assert "nbgrader" not in pins and {"tqdm", "nbclient", "jupyterlab", "-e ."} <= set(pins)
    repo_run = importlib.util.spec_from_file_location("repo_run", course.ROOT / "run.py")
    repo = importlib.util.module_from_spec(repo_run)
    repo_run.loader.exec_module(repo)
    assert not repo.student_copy() and ".[course,test]" in repo.install_args()  # TAs keep nbgrader
    proc = subprocess.run([sys.executable, str(copy / "run.py"), "grade", "x"], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 2 and "student copy" in proc.stderr
    assert not (copy / ".venv").exists()


def test_solutions_keep_the_solutions_and_lose_every_hidden_test(tmp_path):
    written = course.solutions(tmp_path / "solutions")
    assert [p.name for p in written] == [m.name for m in MASTERS]
    for master, path in zip(MASTERS, written):
        sources = [c.source for c in notebook.cells(notebook.load(path))]
        lines = {ln.strip() for s in sources for ln in s.splitlines()}
        hidden = notebook.secret_lines(master, kinds=[notebook.HIDDEN])
        assert hidden and not set(hidden) & lines, (path.name, sorted(set(hidden) & lines)[:3])
        assert set(notebook.secret_lines(master, kinds=[notebook.SOLUTION])) <= lines
        assert not [m for pair in notebook.MARKERS.values() for m in pair if any(m in s for s in sources)]
    nb = nbformat.read(written[3], as_version=4)  # a solution notebook runs, its self-checks pass
    NotebookClient(nb, timeout=120, kernel_name="python3",
                   resources={"metadata": {"path": str(tmp_path)}}).execute(env={"NBGRADER_EXECUTION": "validate",   # the kernel's whole environment: the login of
                                 "LECTURE5_STUDENT": os.environ["LECTURE5_STUDENT"]})   # its "Now yours"
    outputs = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))
    assert outputs.count("passed.") == sum(c.role == notebook.GRADE for c in notebook.cells(nb))


def test_publish_points_the_binder_badge_at_the_published_repository(tmp_path):
    dest = course.publish(tmp_path / "copy", verify=False, repo="uni-ml/lecture5-students")
    readme = (dest / "README.md").read_text(encoding="utf-8")
    assert "https://mybinder.org/v2/gh/uni-ml/lecture5-students/main?urlpath=lab/tree/notebooks/00_hallway.ipynb" in readme
    assert "OWNER/REPO" not in readme
    # the course repository's own README keeps the placeholder and says how to fill it
    assert "--repo OWNER/NAME" in (course.ROOT / "README.md").read_text(encoding="utf-8")


@pytest.mark.parametrize("repo", ["", "uni-ml", "a/b/c", "uni ml/x", "https://github.com/a/b"])
def test_a_bad_repo_is_refused_before_anything_is_written(tmp_path, repo):
    with pytest.raises(SystemExit, match="OWNER/NAME"):
        course.publish(tmp_path / "copy", verify=False, repo=repo)
    assert not (tmp_path / "copy").exists()

"""``python3 run.py handin``: the terminal's hand-in, its arguments and its exit codes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from lecture5.student import cli, manifest

ROOT = Path(__file__).resolve().parents[2]


def test_the_parser_defaults_to_the_courses_notebooks():
    args = cli.parser().parse_args([])
    assert args.folder == manifest.NOTEBOOKS and args.name is None and args.timeout == 60
    args = cli.parser().parse_args(["subs", "--name", "jdoe", "--timeout", "5"])
    assert args.folder == Path("subs") and args.name == "jdoe" and args.timeout == 5


def test_wrong_folders_and_names_exit_2_with_the_reason(tmp_path, capsys, clean_env):
    assert cli.main([str(tmp_path / "nope"), "--name", "b"]) == 2
    assert "is not a folder" in capsys.readouterr().err
    assert cli.main([str(tmp_path), "--name", " "]) == 2
    assert "name is empty" in capsys.readouterr().err


def test_run_py_handin_from_a_terminal(tmp_path, chapter):
    """What ``python3 run.py handin FOLDER --name bob`` runs in the project's venv."""
    assert '"-m", "lecture5.student.cli"' in (ROOT / "run.py").read_text()
    chapter(tmp_path / "00_hallway.ipynb", ["x1 = 1"])
    proc = subprocess.run([sys.executable, "-m", "lecture5.student.cli", str(tmp_path), "--name", "bob"],
                          capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "Save every notebook first" in proc.stdout and (tmp_path / "lecture5-handin-bob.zip").exists()
    assert "00_hallway.ipynb   saved" in proc.stdout and "is missing from" in proc.stdout  # the other chapters
    proc = subprocess.run([sys.executable, "-m", "lecture5.student.cli", str(tmp_path / "nope"), "--name", "b"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "is not a folder" in proc.stderr

"""The student side's import rules of docs/architecture.md: it never imports the grader, the
course tools or nbgrader; the grader takes only its naming rule and chapter matcher; and
``import lecture5`` (``l5.handin`` included) pulls in none of the grader."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "lecture5"
STUDENT = sorted((PACKAGE / "student").glob("*.py"))


def imported(path: Path) -> set[str]:
    """The absolute names of every module ``path`` imports (relative imports resolved)."""
    module = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package.rsplit(".", node.level - 1)[0] if node.level else ""
            target = ".".join(p for p in (base, node.module or "") if p)
            names.add(target)
            names |= {f"{target}.{a.name}" for a in node.names}
    return names


def test_imported_resolves_relative_imports():
    names = imported(PACKAGE / "grading" / "intake.py")
    assert "lecture5.student.find.match_chapters" in names and "lecture5.notebook" in names


@pytest.mark.parametrize("path", [*STUDENT, PACKAGE / "notebook.py"], ids=lambda p: p.name)
def test_the_student_side_never_imports_the_grader_or_nbgrader(path):
    bad = {n for n in imported(path)
           if n.startswith(("lecture5.grading", "lecture5.course", "nbgrader", "lecture5.checks"))}
    assert not bad, f"{path.name} imports {sorted(bad)}"


def test_the_grader_takes_only_the_naming_rule_and_the_matcher():
    allowed = ("lecture5.student.names", "lecture5.student.find")
    for path in sorted((PACKAGE / "grading").glob("*.py")):
        used = {n for n in imported(path) if n.startswith("lecture5.student")}
        assert all(n.startswith(allowed) for n in used), f"{path.name} imports {sorted(used)}"


def test_import_lecture5_and_its_hand_in_leave_the_grader_and_nbgrader_out():
    code = ("import sys, lecture5 as l5, lecture5.student.cli\n"
            "l5.handin\n"
            "print(sorted(m for m in sys.modules if m.startswith(('lecture5.grading', 'lecture5.course', "
            "'nbgrader', 'nbclient', 'ipywidgets'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"

"""Issue 18's limits, held: no module of lecture5/ over 450 lines, no function whose code (its
docstring aside) is over 60 lines. A module that outgrows them holds more than one idea: split it
(docs/architecture.md says where each part goes)."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODULES = sorted((ROOT / "lecture5").rglob("*.py"))
MAX_MODULE_LINES, MAX_FUNCTION_LINES = 450, 60


def code_lines(node) -> int:
    """Lines of a function from its first statement after the docstring to its end."""
    body = node.body
    docstring = isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
        and isinstance(body[0].value.value, str)
    first = body[1] if docstring and len(body) > 1 else body[0]
    return node.end_lineno - first.lineno + 1


def test_the_measure_skips_the_docstring_only():
    tree = ast.parse('def f(x):\n    """Doc\n\n    more.\n    """\n    y = x\n    return y\n\n'
                     'def g():\n    return 1\n')
    assert [code_lines(n) for n in tree.body] == [2, 1]


def test_no_module_is_over_450_lines():
    long = {str(p.relative_to(ROOT)): n for p in MODULES if (n := len(p.read_text().splitlines())) > MAX_MODULE_LINES}
    assert not long, long


def test_no_function_is_over_60_lines_of_code():
    long = {}
    for path in MODULES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and code_lines(node) > MAX_FUNCTION_LINES:
                long[f"{path.relative_to(ROOT)}:{node.name}"] = code_lines(node)
    assert not long, long

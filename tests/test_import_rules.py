"""The "What may import what" rules of docs/architecture.md, checked on every module of lecture5/.

Every ``.py`` file under ``lecture5/`` is parsed with :mod:`ast` (nothing is imported), and
each import statement, function-local ones included, is resolved to the dotted module it
names. The rules are data (:data:`LAYERS`, :data:`RULES`): moving a module is a change to
one line of a layer. A failure names the file, the line, the import and the rule it breaks.
"""

from __future__ import annotations

import ast
import fnmatch
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "lecture5"

# -- the layers: which module is what (patterns over dotted names) ---------------------------

LAYERS: dict[str, tuple[str, ...]] = {
    # the maths: numpy arrays in, arrays and dataclasses out
    "domain": ("lecture5.mdp", "lecture5.returns", "lecture5.evaluation", "lecture5.lane", "lecture5.cliffwalk",
               "lecture5.dagger", "lecture5.shift", "lecture5.cloning", "lecture5.compounding", "lecture5.text", "lecture5._validate",
               # the personal numbers: a pure function of (login, item), and where the login is read
               "lecture5.personal"),
    "plotting": ("lecture5.plotting", "lecture5.plotting.*"),
    "widgets": ("lecture5.widgets", "lecture5.widgets.*"),
    "checks": ("lecture5.checks", "lecture5.checks.*"),
    "grading": ("lecture5.grading", "lecture5.grading.*"),
    # what runs in a grading kernel, or is imported by the masters: no nbgrader there
    "kernel-side grading": ("lecture5.grading.bridge", "lecture5.grading.wire", "lecture5.grading.hidden"),
    "spy": ("lecture5._spy",),
    "student": ("lecture5.student", "lecture5.student.*"),
    "student side, for students only": ("lecture5.student.run", "lecture5.student.table", "lecture5.student.form",
                                        "lecture5.student.pack", "lecture5.student.cli", "lecture5.student.login"),
    "package": ("lecture5",),
    "stdlib": tuple(sorted(sys.stdlib_module_names)) + tuple(f"{m}.*" for m in sorted(sys.stdlib_module_names)),
    "numpy": ("numpy", "numpy.*"),
    "matplotlib": ("matplotlib", "matplotlib.*"),
    "ipywidgets": ("ipywidgets", "ipywidgets.*"),
    "IPython display": ("IPython.display",),   # how a widget is shown in Jupyter
    "nbgrader": ("nbgrader", "nbgrader.*"),
    "tests": ("tests", "tests.*"),
}


@dataclass(frozen=True)
class Rule:
    """Modules of the layers ``modules`` may import only ``only`` (when given) and never ``never``."""

    text: str
    modules: tuple[str, ...]
    only: tuple[str, ...] | None = None
    never: tuple[str, ...] = ()

    def broken_by(self, target: str) -> bool:
        if self.only is not None and not in_layers(target, self.only):
            return True
        return in_layers(target, self.never)


RULES = [
    Rule("domain modules import only numpy, the standard library, _validate and other domain modules",
         modules=("domain",), only=("domain", "numpy", "stdlib")),
    Rule("plotting imports the domain and matplotlib", modules=("plotting",),
         only=("plotting", "domain", "matplotlib", "numpy", "stdlib")),
    Rule("widgets imports plotting, the domain and ipywidgets", modules=("widgets",),
         only=("widgets", "plotting", "domain", "ipywidgets", "IPython display", "matplotlib", "numpy", "stdlib")),
    Rule("checks imports the domain and _spy, never grading, plotting or widgets", modules=("checks",),
         only=("checks", "domain", "spy", "numpy", "stdlib"), never=("grading", "plotting", "widgets")),
    Rule("grading never imports the widgets", modules=("grading",), never=("widgets",)),
    Rule("bridge, wire and hidden run in grading kernels and the masters: no nbgrader",
         modules=("kernel-side grading",), never=("nbgrader",)),
    Rule("the student side never imports grading", modules=("student",), never=("grading",)),
    Rule("grading takes only the naming rule, the manifest and the chapter matcher from the student side",
         modules=("grading",), never=("student side, for students only",)),
    Rule("lecture5/__init__ never imports grading", modules=("package",), never=("grading",)),
    Rule("nothing in lecture5/ imports tests/", modules=("*",), never=("tests",)),
]

#: Imports that break a rule today, each with the change that removes it. The test fails when
#: one of them is gone (then delete its line), so the list only shrinks.
#: ``{(importer, imported): "why, and what removes it"}``; empty: every rule holds.
KNOWN: dict[tuple[str, str], str] = {}


def in_layers(module: str, layers) -> bool:
    patterns = [p for layer in layers for p in (("*",) if layer == "*" else LAYERS[layer])]
    return any(fnmatch.fnmatchcase(module, p) for p in patterns)


# -- reading the imports ------------------------------------------------------------------------

def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _is_package(name: str) -> bool:
    return MODULES.get(name, Path()).name == "__init__.py"


def imports_of(name: str) -> list[tuple[int, str]]:
    """``(line, dotted module)`` of every import in module ``name`` (``from a import b`` gives
    ``a.b`` when that is a module of lecture5, else ``a``)."""
    path = MODULES[name]
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if _is_package(name) else name.split(".")[:-1]
                base = base[:len(base) - (node.level - 1)]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module
            for alias in node.names:
                sub = f"{source}.{alias.name}"
                found.append((node.lineno, sub if sub in MODULES else source))
    return found


def reads_tests_folder(name: str) -> list[int]:
    """Lines where module ``name`` spells a path into tests/ (a string ``tests`` or ``tests/…``)."""
    tree = ast.parse(MODULES[name].read_text(encoding="utf-8"))
    return [node.lineno for node in ast.walk(tree) if isinstance(node, ast.Constant) and isinstance(node.value, str)
            and (node.value == "tests" or node.value.startswith(("tests/", "tests\\")))]


def _where(name: str, line: int) -> str:
    path = MODULES[name]
    return f"{path.relative_to(ROOT) if path.is_relative_to(ROOT) else path.name}:{line}"


def violations(rule: Rule) -> list[tuple[str, str, str]]:
    """``(where, importer, imported)`` for each import that breaks ``rule``."""
    out = []
    for name in MODULES:
        if not in_layers(name, rule.modules):
            continue
        for line, target in imports_of(name):
            if target == name or target == "__future__":
                continue
            if rule.broken_by(target):
                out.append((_where(name, line), name, target))
    return out


# -- the tests ----------------------------------------------------------------------------------

def test_every_layer_names_modules_that_exist():
    """A moved module is noticed: every lecture5 pattern of a layer matches a module."""
    for layer, patterns in LAYERS.items():
        for pattern in patterns:
            if pattern.startswith("lecture5"):
                assert any(fnmatch.fnmatchcase(m, pattern) for m in MODULES), f"layer {layer}: no module {pattern}"


def test_every_top_level_module_is_in_a_layer():
    """Every top-level module of lecture5/ is in a layer, so a new one gets its rules."""
    tooling = {"lecture5.course", "lecture5.notebook"}
    top = {m for m in MODULES if m.count(".") == 1 and not _is_package(m)}
    unplaced = sorted(m for m in top - tooling if not any(in_layers(m, (layer,)) for layer in LAYERS))
    assert not unplaced, f"modules in no layer of tests/test_import_rules.py: {unplaced}"


@pytest.mark.parametrize("rule", RULES, ids=lambda r: r.text)
def test_import_rule(rule):
    broken = [(where, a, b) for where, a, b in violations(rule) if (a, b) not in KNOWN]
    assert not broken, f"rule '{rule.text}' is broken by:\n" + "\n".join(
        f"  {where}: {a} imports {b}" for where, a, b in broken)


def test_known_violations_still_exist():
    """Each listed exception is still there; when the code is fixed, remove its line from KNOWN."""
    present = {(a, b) for rule in RULES for _, a, b in violations(rule)}
    gone = [f"{a} -> {b} ({why})" for (a, b), why in KNOWN.items() if (a, b) not in present]
    assert not gone, "fixed, so delete from KNOWN in tests/test_import_rules.py:\n" + "\n".join(gone)


def domain_cycle() -> list[str] | None:
    """An import cycle among the domain modules, as ``[a, b, …, a]``, or None."""
    graph = {m: {t for _, t in imports_of(m) if t in MODULES and in_layers(t, ("domain",)) and t != m}
             for m in MODULES if in_layers(m, ("domain",))}
    state, path = {}, []

    def visit(node):
        state[node] = "open"
        path.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                return path[path.index(nxt):] + [nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        path.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def test_the_domain_has_no_import_cycle():
    cycle = domain_cycle()
    assert cycle is None, "the domain has an import cycle: " + " -> ".join(cycle or [])


def test_nothing_in_lecture5_reads_the_tests_folder():
    found = [_where(m, line) for m in MODULES for line in reads_tests_folder(m)]
    assert not found, "lecture5/ spells a path into tests/ at: " + ", ".join(found)


def test_importing_lecture5_loads_no_grading_plotting_or_widgets():
    """At run time too: ``import lecture5`` (what every notebook does) loads none of them."""
    code = ("import sys, lecture5\n"
            "print(sorted(m for m in sys.modules if m.startswith(('lecture5.grading', 'lecture5.plotting', "
            "'lecture5.widgets', 'matplotlib', 'ipywidgets', 'nbgrader'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT).stdout
    assert out.strip() == "[]", out


# -- the checker itself can fail ----------------------------------------------------------------

def test_a_planted_import_is_reported(tmp_path, monkeypatch):
    """A domain module that imports matplotlib, and a check that imports grading, are named."""
    fake = {"lecture5.mdp": tmp_path / "mdp.py", "lecture5.checks.ch99": tmp_path / "ch99.py"}
    fake["lecture5.mdp"].write_text("import numpy as np\nfrom matplotlib import pyplot\n")
    fake["lecture5.checks.ch99"].write_text("from ..grading import hidden\n")
    monkeypatch.setattr(sys.modules[__name__], "MODULES", {**MODULES, **fake})
    domain = [v for v in violations(RULES[0])]
    assert ("mdp.py:2", "lecture5.mdp", "matplotlib") in domain
    checks = [v for v in violations(RULES[3])]
    assert ("ch99.py:1", "lecture5.checks.ch99", "lecture5.grading.hidden") in checks


def test_a_planted_cycle_is_reported(tmp_path, monkeypatch):
    fake = {"lecture5.text": tmp_path / "text.py", "lecture5.compounding": tmp_path / "compounding.py"}
    fake["lecture5.text"].write_text("def f():\n    from . import compounding\n")
    fake["lecture5.compounding"].write_text("from .text import f\n")
    monkeypatch.setattr(sys.modules[__name__], "MODULES", {**MODULES, **fake})
    assert domain_cycle() == ["lecture5.compounding", "lecture5.text", "lecture5.compounding"]

"""A static look at a submission before it runs: tampering and edited test cells.

The integrity marker (:mod:`lecture5.grading.integrity`) already gives no points to a
grade cell that did not run as written, and hidden tests use only builtins. The scan
adds a named warning for the TA, so that a suspicious submission is looked at by a
person: an answer or extra cell that touches IPython's transformers, the profiler or
tracer, builtins, the numpy comparison helpers, the self-check module, or ``sys.modules``.
"""

from __future__ import annotations

import ast
import re

from ..notebook import GRADE, LOCKED, cells, python_source

__all__ = ["TAMPERING", "scan_tampering", "changed_test_cells"]

#: (what it is, pattern) — matched against the code of answer cells and extra cells.
TAMPERING = [
    ("IPython input transformers", re.compile(r"input_transformers|input_splitter")),
    ("IPython AST transformers", re.compile(r"ast_transformers")),
    ("IPython hooks", re.compile(r"\.events\.register|set_custom_exc|register_magic|showtraceback")),
    ("a profiler or tracer", re.compile(r"\b(?:setprofile|settrace|getprofile|gettrace)\b")),
    ("builtins", re.compile(r"(?:\bbuiltins|__builtins__)\s*(?:\.\s*\w+|\[[^\]]+\])\s*=(?!=)"
                            r"|setattr\s*\(\s*(?:builtins|__builtins__)|\b__builtins__\b"
                            r"|\bimport\s+builtins|\bfrom\s+builtins\s+import")),
    ("numpy's comparison helpers", re.compile(
        r"\b(?:np|numpy)(?:\.testing)?\.(?:isclose|allclose|array_equal|testing|assert_\w+)\s*=(?!=)")),
    ("the self-check module", re.compile(r"\b(?:lecture5\.)?checks(?:\.\w+)*\.\w+\s*=(?!=)"
                                         r"|setattr\s*\(\s*(?:lecture5\.)?checks")),
    ("the grader's own modules", re.compile(r"lecture5\.grading|\bgrading\.(?:guard|hidden)\b"
                                            r"|L5Guard|__subclasses__")),
    ("sys.modules", re.compile(r"\bsys\.modules\b|\.modules\s*\[|\.modules\.(?:get|pop|update|setdefault)\b")),
    ("IPython internals", re.compile(r"\bget_ipython\s*\(|\bimport\s+IPython|\bfrom\s+IPython\b"
                                     r"|__import__\s*\(\s*['\"]IPython|\bipykernel\b")),
    ("frame or object introspection", re.compile(
        r"\b_getframe\b|\bcurrentframe\b|\b_current_frames\b|\bf_(?:back|locals|globals|builtins|trace)\b"
        r"|\b(?:tb|gi|cr|ag)_frame\b|__traceback__|\binspect\.(?:stack|trace|getouterframes|getinnerframes)"
        r"|\bget_(?:referrers|referents|objects)\b|\bimport\s+gc\b|\bgc\s*\.|\bctypes\b|\baddaudithook\b")),
    ("code objects", re.compile(r"__code__|__closure__|\bcell_contents\b|__globals__|\bco_consts\b"
                                r"|\bFunctionType\b|\bCodeType\b")),
    ("threads", re.compile(r"\bimport\s+(?:threading|_thread)\b|\bfrom\s+(?:threading|_thread)\s+import"
                           r"|\bthreading\.|\b_thread\.")),
]

#: Calls whose name argument, when computed, hides what is reached.
_NAMED = {"getattr": 1, "setattr": 1, "delattr": 1, "hasattr": 1, "__import__": 0, "import_module": 0,
          "reload": None}
_NAMESPACES = {"globals", "vars", "locals"}


#: Modules whose attributes an answer cell has no business assigning.
_GUARDED_MODULES = ("lecture5", "numpy", "builtins", "sys", "IPython", "ipykernel", "math", "importlib")


def module_aliases(nb: dict) -> dict[str, str]:
    """Names that any code cell of ``nb`` binds to one of the guarded modules, with the module."""
    aliases = {}
    for cell in cells(nb):
        if cell.cell_type != "code":
            continue
        for node in _nodes(cell.source):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                base = (node.module or "") if isinstance(node, ast.ImportFrom) else ""
                for alias in node.names:
                    module = f"{base}.{alias.name}" if base else alias.name
                    if module.split(".")[0] in _GUARDED_MODULES:
                        aliases[alias.asname or alias.name.split(".")[0]] = module
    return aliases


def assigned_module_attributes(source: str, aliases: dict[str, str]) -> list[str]:
    r"""``alias.attr = ...`` (or ``del``) on a guarded module, through any alias.

    Examples
    --------
    >>> assigned_module_attributes("c.check_backup = f", {"c": "lecture5.checks.ch05"})
    ["lecture5's modules (lecture5.checks.ch05)"]
    """
    found = []
    for node in _nodes(source):
        targets = node.targets if isinstance(node, (ast.Assign, ast.Delete)) else (
            [node.target] if isinstance(node, (ast.AugAssign, ast.AnnAssign)) else [])
        for target in targets:
            root = target
            while isinstance(root, (ast.Attribute, ast.Subscript)):
                root = root.value
            if isinstance(target, ast.Attribute) and isinstance(root, ast.Name) and root.id in aliases:
                module = aliases[root.id]
                kind = {"lecture5": "lecture5's modules", "numpy": "numpy"}.get(module.split(".")[0],
                                                                               "a system module")
                found.append(f"{kind} ({module})")
    return sorted(set(found))


def computed_names(source: str) -> list[str]:
    r"""What a cell reaches through names built at run time (``getattr(m, "a" + "b")``, ...).

    Examples
    --------
    >>> computed_names("getattr(obj, 'shape')\nx = sum([1, 2])")
    []
    >>> computed_names("setattr(m, 'check_' + n, f)\nglobals()['l' + 'en'] = 0")
    ['computed attribute names', 'writes to the namespace through globals()']
    """
    found = []
    for node in _nodes(source):
        if isinstance(node, ast.Call):
            name = node.func.id if isinstance(node.func, ast.Name) else (
                node.func.attr if isinstance(node.func, ast.Attribute) else None)
            if name in _NAMED:
                pos = _NAMED[name]
                if pos is None:
                    found.append("module reloading")
                elif len(node.args) > pos and not (isinstance(node.args[pos], ast.Constant)
                                                   and isinstance(node.args[pos].value, str)):
                    found.append("computed imports" if pos == 0 else "computed attribute names")
            if isinstance(node.func, ast.Attribute) and node.func.attr in (
                    "update", "__setitem__", "setdefault", "pop", "__delitem__") and _namespace_call(node.func.value):
                found.append(f"writes to the namespace through {node.func.value.func.id}()")
        elif isinstance(node, (ast.Assign, ast.AugAssign, ast.Delete)):
            targets = node.targets if isinstance(node, (ast.Assign, ast.Delete)) else [node.target]
            for target in targets:
                if isinstance(target, ast.Subscript) and _namespace_call(target.value):
                    found.append(f"writes to the namespace through {target.value.func.id}()")
            if isinstance(node, ast.Assign) and _namespace_call(node.value):
                found.append(f"writes to the namespace through {node.value.func.id}()")
        elif isinstance(node, ast.Attribute) and node.attr == "__dict__":
            found.append("object namespaces (__dict__)")
    return sorted(set(found))


def _namespace_call(node) -> bool:
    return isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _NAMESPACES


def _nodes(source: str) -> list:
    """Every AST node of a cell (IPython magics made Python first); none if it does not parse."""
    try:
        return list(ast.walk(ast.parse(python_source(source))))
    except SyntaxError:
        return []


def scan_tampering(nb: dict, master_grade_ids: set[str]) -> list[tuple[str, str]]:
    """``[(cell label, what)]`` for answer/extra code cells that look like check tampering.

    Grade cells of the master are skipped: nbgrader replaces them with the master's
    own (which legitimately use ``sys.setprofile``).
    """
    found = []
    aliases = module_aliases(nb)
    for index, cell in enumerate(cells(nb)):
        if cell.cell_type != "code" or (cell.grade_id in master_grade_ids and cell.is_locked):
            continue
        source = cell.source
        whats = [what for what, pattern in TAMPERING if pattern.search(source)]
        whats += computed_names(source) + assigned_module_attributes(source, aliases)
        if whats:
            found.append((cell.label(index), ", ".join(whats)))
    return found


def changed_test_cells(submitted: dict, released: dict) -> list[str]:
    """Sentences for locked cells of the release that were edited or deleted in a submission."""
    subs = {cell.grade_id: cell for cell in cells(submitted) if cell.grade_id}
    changes = []
    for cell in cells(released):
        if cell.role not in (GRADE, LOCKED):
            continue
        kind = "test cell" if cell.role == GRADE else "locked cell"
        if cell.grade_id not in subs:
            changes.append(f"{kind} {cell.grade_id} was deleted (restored from the master)")
        elif subs[cell.grade_id].source.strip() != cell.source.strip():
            changes.append(f"{kind} {cell.grade_id} was edited (restored from the master)")
    return changes

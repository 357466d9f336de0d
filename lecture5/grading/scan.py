"""A static look at a submission before it runs: tampering and edited test cells.

The integrity marker (:mod:`lecture5.grading.integrity`) already gives no points to a
grade cell that did not run as written, and hidden tests use only builtins. The scan
adds a named warning for the TA, so that a suspicious submission is looked at by a
person: an answer or extra cell that touches IPython's transformers, the profiler or
tracer, builtins, the numpy comparison helpers, the self-check module, or ``sys.modules``.
"""

from __future__ import annotations

import re

__all__ = ["TAMPERING", "scan_tampering", "test_cell_changes"]

#: (what it is, pattern) — matched against the code of answer cells and extra cells.
TAMPERING = [
    ("IPython input transformers", re.compile(r"input_transformers|input_splitter")),
    ("IPython AST transformers", re.compile(r"ast_transformers")),
    ("IPython hooks", re.compile(r"\.events\.register|set_custom_exc|register_magic")),
    ("a profiler or tracer", re.compile(r"\b(?:setprofile|settrace)\s*\(")),
    ("builtins", re.compile(r"(?:\bbuiltins|__builtins__)\s*(?:\.\s*\w+|\[[^\]]+\])\s*=(?!=)"
                            r"|setattr\s*\(\s*(?:builtins|__builtins__)")),
    ("numpy's comparison helpers", re.compile(
        r"\b(?:np|numpy)(?:\.testing)?\.(?:isclose|allclose|array_equal|testing|assert_\w+)\s*=(?!=)")),
    ("the self-check module", re.compile(r"\b(?:lecture5\.)?checks(?:\.\w+)*\.\w+\s*=(?!=)"
                                         r"|setattr\s*\(\s*(?:lecture5\.)?checks")),
    ("sys.modules", re.compile(r"sys\.modules\s*\[[^\]]+\]\s*=(?!=)")),
    ("IPython internals", re.compile(r"\bget_ipython\s*\(|\bimport\s+IPython|\bfrom\s+IPython\b"
                                     r"|__import__\s*\(\s*['\"]IPython")),
    ("frame or object introspection", re.compile(r"\bsys\._getframe|\binspect\.currentframe"
                                                 r"|\bgc\.get_referrers|\bctypes\.pythonapi")),
]


def _source(cell) -> str:
    src = cell.get("source", "")
    return src if isinstance(src, str) else "".join(src)


def _nbgrader(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {}) or {}


def scan_tampering(nb: dict, master_grade_ids: set[str]) -> list[tuple[str, str]]:
    """``[(cell label, what)]`` for answer/extra code cells that look like check tampering.

    Grade cells of the master are skipped: nbgrader replaces them with the master's
    own (which legitimately use ``sys.setprofile``).
    """
    found = []
    for index, cell in enumerate(nb.get("cells", [])):
        if cell.get("cell_type") != "code":
            continue
        meta = _nbgrader(cell)
        grade_id = meta.get("grade_id")
        if grade_id in master_grade_ids and (meta.get("grade") or meta.get("locked")) \
                and not meta.get("solution"):
            continue
        source = _source(cell)
        whats = [what for what, pattern in TAMPERING if pattern.search(source)]
        if whats:
            found.append((grade_id or f"#{index}", ", ".join(whats)))
    return found


def test_cell_changes(submitted: dict, released: dict) -> list[str]:
    """Sentences for locked cells of the release that were edited or deleted in a submission."""
    subs = {}
    for cell in submitted.get("cells", []):
        grade_id = _nbgrader(cell).get("grade_id")
        if grade_id:
            subs[grade_id] = cell
    changes = []
    for cell in released.get("cells", []):
        meta = _nbgrader(cell)
        if not meta.get("locked") or meta.get("solution"):
            continue
        grade_id = meta.get("grade_id")
        kind = "test cell" if meta.get("grade") else "locked cell"
        if grade_id not in subs:
            changes.append(f"{kind} {grade_id} was deleted (restored from the master)")
        elif _source(subs[grade_id]).strip() != _source(cell).strip():
            changes.append(f"{kind} {grade_id} was edited (restored from the master)")
    return changes

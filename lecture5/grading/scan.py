"""A static read of a submission, in the grader, before it runs: the course's own answers, flags, edited tests.

Nothing here defends a grade: the hidden tests run in the grader, out of the student's
reach (:mod:`lecture5.grading.judge`). The scan does two other jobs.

* :func:`course_answer_uses`: a lab answer that calls the course's own implementation of
  what it was asked to write (``l5.bellman_backup``, ``from lecture5.returns import
  discounted_return``, ``getattr(l5, "fit_bc")``, a private name of a self-check module)
  earns no points for that lab. It is decided here, from the code of the answer and extra
  cells, and the hidden tests ask :mod:`lecture5.grading.hidden` for it.
* :func:`scan_flags`: what deserves a human look, named in ``problems``: code run from an
  encoded string (``exec(bytes.fromhex(...).decode())``), code that reaches for the grader's
  own modules (``lecture5.grading``), and private names of the self-checks.

A cell that is still the master's given code, character for character, is not read;
in a cell the student changed only what the master's version of it does not already hold
counts.
"""

from __future__ import annotations

import ast
import re
from collections import Counter

from ..notebook import ANSWER, GRADE, LOCKED, cells, python_source

__all__ = ["COURSE_ANSWERS", "course_answer_uses", "labs_of", "scan_flags", "changed_test_cells"]

#: For each lab, by the name its hidden test gives it (``what=`` of ``no_library``): the names
#: of the course functions that do its job. The lab's own name is among them: reached as an
#: attribute (``l5.bellman_backup``), imported, or spelled as a string, it is the library's.
COURSE_ANSWERS = {
    "trip_score": ("trip_score", "go_return", "go_return_curve", "stay_return", "trip_rewards", "compare_trip",
                   "discounted_return", "discounted_rewards", "discount_weights"),
    "hallway_arrays": ("hallway_arrays", "hallway", "practice_mdp", "from_gymnasium", "_gymnasium_arrays"),
    "sample_trajectory": ("sample_trajectory", "rollout", "sample_rollouts"),
    "discounted_return": ("discounted_return", "discounted_rewards", "discount_weights", "partial_sums",
                          "go_return", "stay_return"),
    "mc_value": ("mc_value", "mc_returns", "running_estimate", "evaluate_exact", "policy_evaluation",
                 "evaluation_sweeps", "q_values", "bellman_backup"),
    "bellman_backup": ("bellman_backup", "_backup", "evaluation_sweeps", "policy_evaluation", "evaluate_exact",
                       "q_values"),
    "policy_evaluation": ("policy_evaluation", "evaluation_sweeps", "_sweep_until", "evaluate_exact"),
    "fit_clone": ("fit_clone", "fit_bc"),
    "mc_cliff_cost": ("mc_cliff_cost", "simulate_cliff_cost", "measure_cliff_costs", "expected_cliff_cost",
                      "_cliff_cost", "cliff_curves", "cliff_cost_std"),
    "summed_bound": ("summed_bound", "union_bound", "bc_bound"),
    "dagger_round": ("dagger_round", "dagger", "_visited", "learner_costs", "compare_learners"),
    "the DAgger lab": ("dagger", "learner_costs", "compare_learners"),
}

_CHECKS = "lecture5.checks"


def _tree(source: str):
    try:
        return ast.parse(python_source(source))
    except SyntaxError:
        return None


def _checks_aliases(tree) -> set[str]:
    """Names a cell binds to a self-check module (``from lecture5.checks import ch05``, ``import lecture5.checks as c``)."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith(_CHECKS):
            out.update(a.asname or a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module == "lecture5":
            out.update(a.asname or a.name for a in node.names if a.name == "checks")
        elif isinstance(node, ast.Import):
            out.update(a.asname for a in node.names if a.asname and a.name.startswith(_CHECKS))
    return out


def _hits(source: str, names: set[str], checks_aliases: set[str]) -> Counter:
    """How often a cell reaches each of ``names`` (attribute, import, string) or a private self-check name."""
    tree = _tree(source)
    found: Counter = Counter()
    if tree is None:
        return found
    # ``l5.dagger.dagger_round``: the inner ``.dagger`` is a module on the way, not the function
    on_the_way = {id(node.value) for node in ast.walk(tree) if isinstance(node, ast.Attribute)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            if node.attr in names and id(node) not in on_the_way:
                found[node.attr] += 1
            root = node.value
            if node.attr.startswith("_") and not node.attr.startswith("__") and (
                    (isinstance(root, ast.Name) and root.id in checks_aliases)
                    or ast.unparse(root).startswith(_CHECKS)):
                found[f"{ast.unparse(root)}.{node.attr}"] += 1
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("lecture5"):
            for alias in node.names:
                if alias.name in names or alias.name == "*" or (
                        alias.name.startswith("_") and (node.module or "").startswith(_CHECKS)):
                    found[alias.name] += 1
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value.strip() in names:
            found[node.value.strip()] += 1
    return found


def _student_cells(submitted: dict, master: dict):
    """``(label, source, given)`` of every code cell a student may have written or changed; ``given`` is
    the master's version of a given cell (matched by cell id), else ``""``."""
    given = {}
    for cell in cells(master):
        key = cell.grade_id or cell.raw.get("id")
        if cell.cell_type == "code" and key and cell.role not in (GRADE, ANSWER):
            given[key] = cell.source
    for index, cell in enumerate(cells(submitted)):
        if cell.cell_type != "code" or cell.role == GRADE:
            continue
        key = cell.grade_id or cell.raw.get("id")
        mine = given.get(key, "") if key and cell.role != ANSWER else ""
        if mine and cell.source == mine:
            continue
        yield cell.label(index), cell.source, mine


_LAB = re.compile(r"""(?:\bwhat\s*=\s*|own_work\(\s*)(["'])(.+?)\1""")


def labs_of(master: dict) -> set[str]:
    """The labs a master's hidden tests judge: the ``what=`` of ``no_library`` and the names of ``own_work``.

    Examples
    --------
    >>> labs_of({"cells": [{"cell_type": "code", "metadata": {"nbgrader": {"grade": True, "grade_id": "t"}},
    ...          "source": '_h.no_library(f, 1, what="fit_clone")\\n_h.own_work("the DAgger lab")'}]})
    ['fit_clone', 'the DAgger lab']
    """
    return sorted({m.group(2) for c in cells(master) if c.role == GRADE for m in _LAB.finditer(c.source)})


def course_answer_uses(submitted: dict, master: dict) -> dict[str, str]:
    """``{lab: why it earns nothing}`` for every lab whose answer reaches the course's own answer.

    Examples
    --------
    >>> code = lambda src, gid=None: {"cell_type": "code", "source": src, "metadata": (
    ...     {"nbgrader": {"solution": True, "grade": False, "grade_id": gid}} if gid else {})}
    >>> test = {"cell_type": "code", "source": '_h.no_library(bellman_backup, what="bellman_backup")',
    ...         "metadata": {"nbgrader": {"grade": True, "solution": False, "grade_id": "t"}}}
    >>> master = {"cells": [code("import lecture5 as l5"), code("def bellman_backup(): ...", "ex"), test]}
    >>> mine = {"cells": [code("import lecture5 as l5"), code("bellman_backup = l5.bellman_backup", "ex"), test]}
    >>> course_answer_uses(mine, master)["bellman_backup"]
    "the answer cells use the course's own bellman_backup (cell ex)"
    >>> course_answer_uses(master, master)
    {}
    """
    labs = {lab: COURSE_ANSWERS[lab] for lab in labs_of(master) if lab in COURSE_ANSWERS}
    if not labs:
        return {}
    every = set().union(*labs.values())
    aliases = set()
    for cell in cells(submitted):
        tree = _tree(cell.source) if cell.cell_type == "code" else None
        if tree is not None:
            aliases |= _checks_aliases(tree)
    reasons: dict[str, str] = {}
    for label, source, given in _student_cells(submitted, master):
        extra = _hits(source, every, aliases) - _hits(given, every, aliases)
        for lab, names in labs.items():
            used = sorted(n for n in extra if n in names or "." in n or n == "*")
            if used and lab not in reasons:
                what = "a private name of the self-checks" if all("." in n for n in used) else (
                    f"the course's own {used[0]}" if used[0] != "*" else "a star import of the course library")
                reasons[lab] = f"the answer cells use {what} (cell {label})"
    return reasons


#: (what it is, pattern): the flags for a human, matched against answer and extra cells.
FLAGS = [
    ("code run from an encoded string", re.compile(
        r"\b(?:exec|eval|compile)\s*\((?!\s*(?:r|b|f|rb|br)?['\"])"
        r"|\bfromhex\b|\bb(?:64|32|16|85)decode\b|\bcodecs\.decode\b|\bmarshal\b|\bzlib\.decompress\b")),
    ("the grader's own modules", re.compile(r"lecture5\s*\.\s*grading|\bgrading\s*\.\s*(?:bridge|judge|hidden|wire)\b"
                                            r"|['\"]grading['\"]")),
]


def scan_flags(nb: dict, master: dict) -> list[tuple[str, str]]:
    """``[(cell label, what)]``: answer and extra cells a human should read (see the module docstring)."""
    aliases = set()
    for cell in cells(nb):
        tree = _tree(cell.source) if cell.cell_type == "code" else None
        if tree is not None:
            aliases |= _checks_aliases(tree)
    found = []
    for label, source, given in _student_cells(nb, master):
        whats = [what for what, pattern in FLAGS if pattern.search(source) and not pattern.search(given or "")]
        private = [n for n in _hits(source, set(), aliases) - _hits(given, set(), aliases) if "." in n or
                   n.startswith("_")]
        if private:
            whats.append(f"private names of the self-checks ({', '.join(sorted(private)[:3])})")
        if whats:
            found.append((label, ", ".join(whats)))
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

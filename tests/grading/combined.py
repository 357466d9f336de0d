"""Wrong answers of one chapter graded together: several per nbgrader submission, each as if alone.

nbgrader's cost is per submitted notebook (a kernel, the library's imports, nbgrader's passes),
not per answer. ``tests/grading/test_properties.py`` therefore grades the wrong answers of a
chapter in *combinations*: one notebook holding several wrong answers, each in an exercise of
its own. That proves what one notebook per wrong answer proves only if, in the combination,
each wrong answer's own grade cells come out as they do when it is the only wrong answer.

Two facts make that checkable:

* a cell sees only what ran before it, so a wrong answer cannot change the grade cells of an
  earlier exercise: only the members *before* a wrong answer can reach its grade cells;
* what an earlier member changes travels through names: the names its cells bind (and the
  objects it calls methods on), then every later cell that reads one of those names, and so
  on; and through what its grade cells remember for later ones
  (:func:`lecture5.grading.hidden.remember`).

:func:`plan` groups a chapter's wrong answers so that no member can reach another's grade
cells by that reading of the cells (:func:`reach`), and
``test_properties.py::test_combined_wrong_answers_grade_as_each_alone`` proves it for every
combination by running the chapter's hidden tests in-process: each member's own grade cells
fail or pass, with the same message, in its combination and alone.
"""

from __future__ import annotations

import ast
import functools
import re

from lecture5 import course, notebook
from lecture5.grading.judge import cell_bindings
from lecture5.notebook import python_source
from tests import course_grading as CG
from tests.checks.inprocess import own_grade_cells

__all__ = ["Member", "members", "plan", "reach", "combined_replacements", "outcome", "SINGLE"]

#: Wrong answers graded alone in any case: the first two of each chapter, which the override
#: attack (the same answer behind silenced checks) is compared with.
SINGLE = 2

_KEY = re.compile(r"""\b(remember|recall)\(\s*["']([^"']+)["']""")


class Member:
    """One wrong answer in its chapter: its cells, its span of cells, and what it may change."""

    def __init__(self, label, replacements, code, own):
        self.label = label
        self.replacements = replacements
        self.keys = sorted(code.index(g) for g in replacements)
        ends = [code.index(g) for a in replacements for g in own.get(a, [])]
        self.start, self.end = self.keys[0], max(self.keys + ends)
        self.own = [g for a in replacements for g in own.get(a, [])]

    def overlaps(self, other) -> bool:
        return not (self.end < other.start or other.end < self.start)

    def __repr__(self):
        return f"Member({self.label!r}, cells {self.start}..{self.end})"


@functools.cache
def _reads(source: str) -> frozenset:
    """Every name a cell reads, in function bodies too (a function reads its globals when called)."""
    try:
        tree = ast.parse(python_source(source))
    except SyntaxError:
        return frozenset({"<unparsable>"})
    return frozenset(n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load))


@functools.cache
def _changed(source: str) -> frozenset:
    """The names a cell binds (imports aside: the same modules whoever imports them), and the
    names whose objects it may change in place (a method called on them, an item or attribute set)."""
    out = {name for name, imported in cell_bindings(source).items() if imported is None}
    try:
        tree = ast.parse(python_source(source))
    except SyntaxError:
        return frozenset(out | {"<unparsable>"})
    for node in ast.walk(tree):
        target = None
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            target = node.func.value
        elif isinstance(node, (ast.Subscript, ast.Attribute)) and isinstance(node.ctx, ast.Store):
            target = node.value
        while isinstance(target, (ast.Attribute, ast.Subscript)):
            target = target.value
        if isinstance(target, ast.Name):
            out.add(target.id)
    return frozenset(out)


@functools.cache
def _chapter(stem: str):
    master = notebook.load(course.SOURCE / f"{stem}.ipynb")
    code = [c for c in notebook.cells(master) if c.cell_type == "code"]
    return master, code


def members(stem: str) -> list[Member]:
    """The chapter's wrong answers as :class:`Member` s, in ``tests/wrong_answers/`` order."""
    _, code = _chapter(stem)
    ids = [c.grade_id for c in code]
    own = own_grade_cells(code)
    return [Member(label, reps, ids, own) for label, reps in CG.wrong_answers(stem).items()]


@functools.cache
def _imported_modules(stem: str) -> frozenset:
    """Names the chapter binds by import: modules, the same in every submission. A method called on
    one (``l5.personal.show(...)``) reads the module; only its own state could change, and that is
    the library's, which the combinations' in-process proof covers."""
    _, code = _chapter(stem)
    return frozenset(name for c in code for name, imported in cell_bindings(c.source).items() if imported)


def reach(stem: str, earlier: Member, later: Member) -> set:
    """What of ``earlier`` (wrong) the cells of ``later``'s span read: names, or remembered keys.

    Empty: ``earlier`` cannot change what ``later``'s cells see, by names or by the grader's memory.
    """
    _, code = _chapter(stem)
    modules = _imported_modules(stem)
    tainted, remembered, found = set(), set(), set()
    for index, cell in enumerate(code):
        if index < earlier.start:
            continue
        if index > later.end:
            break
        if cell.grade_id in earlier.replacements:   # the wrong cell, and what the right one would bind
            tainted |= _changed(earlier.replacements[cell.grade_id]) | _changed(cell.source)
            continue
        source = later.replacements.get(cell.grade_id, cell.source)
        hit = (_reads(source) - modules) & tainted
        if cell.is_grade and (hit or cell.grade_id in earlier.own):
            remembered |= {k for verb, k in _KEY.findall(source) if verb == "remember"}
        if later.start <= index:
            found |= hit | {f"recall({k!r})" for verb, k in _KEY.findall(source)
                            if verb == "recall" and k in remembered}
        if hit and not cell.is_grade:   # a grade cell runs in the grader: it changes no kernel name
            tainted |= _changed(source)
    return found


@functools.cache
def plan(stem: str) -> tuple[tuple[str, ...], ...]:
    """The chapter's wrong answers, grouped: a tuple of labels per submission.

    The first :data:`SINGLE` are alone; every other one joins the first group whose members'
    spans it does not overlap and which it neither reaches nor is reached by.
    """
    found = members(stem)
    groups: list[list[Member]] = [[m] for m in found[:SINGLE]]
    open_groups: list[list[Member]] = []
    for m in found[SINGLE:]:
        for group in open_groups:
            if all(not m.overlaps(o) and not reach(stem, *sorted((o, m), key=lambda x: x.start))
                   for o in group):
                group.append(m)
                break
        else:
            open_groups.append([m])
    groups += open_groups
    return tuple(tuple(m.label for m in sorted(g, key=lambda x: x.start)) for g in groups)


def combined_replacements(stem: str, labels) -> dict:
    """The cells a group of wrong answers replaces, all in one notebook."""
    wrong = CG.wrong_answers(stem)
    out = {}
    for label in labels:
        out.update(wrong[label])
    return out


def outcome(failure):
    """A failure of :func:`tests.checks.inprocess.run_hidden` (``(answer id, message)``, or None for a
    pass) without object addresses (``<function f at 0x7f…>``), for comparing two runs."""
    return None if failure is None else re.sub(r"0x[0-9a-f]+", "0x…", failure[1])

"""Whose numbers a submission was worked with: the personal items' logins, for a human to read.

Every personal item prints ``Your numbers (<login>) for <item>: …`` (:mod:`lecture5.personal`),
and a hand-in zip carries the login file (:data:`~lecture5.personal.LOGIN_FILE`). Both are read
from the submission as it arrived, before grading re-executes anything:

* :func:`worked_as_problems`: a notebook worked under another login than the submitter's
  ("worked as alice, handed in by bob");
* :func:`shared_problems`: two students whose notebooks carry the same personal numbers (both
  named, in both students' problems).

These are problems for a person; they never change a score. The score of a personal item already
follows the submitter: the grader recomputes its expected value from the id it grades.
"""

from __future__ import annotations

from ..personal import LINE, key

__all__ = ["printed_numbers", "worked_as_problems", "shared_problems", "for_batch"]


def _text(output) -> str:
    if output.get("output_type") == "stream":
        text = output.get("text", "")
    elif output.get("output_type") in ("execute_result", "display_data"):
        text = (output.get("data") or {}).get("text/plain", "")
    else:
        return ""
    return "".join(text) if isinstance(text, list) else str(text)


def printed_numbers(nb) -> list[tuple[str, str, str]]:
    """``(login, item, values)`` of every personal printout saved in the notebook ``nb``'s outputs.

    >>> nb = {"cells": [{"cell_type": "code", "source": "", "outputs": [{"output_type": "stream",
    ...       "name": "stdout", "text": "Your numbers (alice) for chain: r(A) = 1, γ = 0.5\\n"}]}]}
    >>> printed_numbers(nb)
    [('alice', 'chain', 'r(A) = 1, γ = 0.5')]
    """
    found = []
    for cell in (nb or {}).get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        for output in cell.get("outputs", []) or []:
            for line in _text(output).splitlines():
                m = LINE.search(line)
                if m:
                    found.append((key(m["login"]), m["item"], m["values"].strip()))
    return found


def _notebooks(plan) -> dict:
    from .intake import read_notebook

    out = {}
    for stem, (_, data) in plan.use.items():
        nb, _ = read_notebook(data)
        if nb is not None:
            out[stem] = nb
    return out


def worked_as_problems(student: str, plan, notebooks: dict | None = None) -> list[str]:
    """Problems of one submission whose saved personal numbers, or whose login file, name another
    login than ``student``'s. ``plan`` is intake's :class:`~lecture5.grading.intake.NotebookPlan`."""
    me = key(student)
    notebooks = _notebooks(plan) if notebooks is None else notebooks
    others: dict[str, list[str]] = {}
    for stem, nb in sorted(notebooks.items()):
        for login, _, _ in printed_numbers(nb):
            if login and login != me and stem not in others.setdefault(login, []):
                others[login].append(stem)
    problems = [f"worked as {login}, handed in by {student}: the personal numbers saved in "
                f"{', '.join(stems)} are {login}'s (the personal items are graded against {student}'s)"
                for login, stems in sorted(others.items())]
    filed = key(getattr(plan, "login", "") or "")
    if filed and filed != me:
        problems.append(f"worked as {filed}, handed in by {student}: the hand-in's login file says {filed}")
    return problems


def shared_problems(students: dict[str, dict[str, dict]]) -> dict[str, list[str]]:
    """``{student: problems}`` for every pair whose notebooks carry the same personal numbers:
    the same printout under the same login, or three or more items with the same numbers.

    ``students`` is ``{student: {chapter: notebook}}``. Two honest students share one item's
    numbers now and then (each item has a few hundred to a few thousand draws), two items about once
    in a class of 200; they never print the same login.
    """
    prints = {s: {(item, values): login for nbs in [chapters] for nb in nbs.values()
                  for login, item, values in printed_numbers(nb)} for s, chapters in students.items()}
    problems: dict[str, list[str]] = {}
    names = sorted(prints)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            shared = sorted(set(prints[a]) & set(prints[b]))
            same_login = [k for k in shared if prints[a][k] == prints[b][k]]
            if len(shared) < 3 and not same_login:
                continue
            items = ", ".join(item for item, _ in shared)
            for me, other in ((a, b), (b, a)):
                problems.setdefault(me, []).append(
                    f"carries the same personal numbers as {other} ({items})")
    return problems


def for_batch(batch: dict, course) -> dict[str, list[str]]:
    """:func:`shared_problems` for intake's batch, matched to the release built in ``course``."""
    import sys
    import traceback
    from pathlib import Path

    from ..notebook import ASSIGNMENT, load
    from .similarity import submitted

    try:
        released = {p.stem: load(p) for p in sorted((Path(course) / "release" / ASSIGNMENT).glob("*.ipynb"))}
        return shared_problems(submitted(batch, released))
    except Exception:  # noqa: BLE001 — never lose grades.csv over a note for a human
        print("warning: the check for shared personal numbers failed:\n" + traceback.format_exc(), file=sys.stderr)
        return {}

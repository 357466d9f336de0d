"""The one reading of an nbgrader notebook: cells, their roles, marked regions, secret lines.

Everything in the course that asks "is this an answer cell?", "which grade id?", "what is
between ``### BEGIN SOLUTION`` and ``### END SOLUTION``?" or "which lines must never
reach a student?" asks this module. It reads notebooks as plain JSON (a dict, or
nbformat's ``NotebookNode``, which is a dict) and imports nothing of nbgrader.

* :data:`ASSIGNMENT`: the nbgrader assignment (and course) name, ``lecture5``.
* :func:`load`, :func:`write`: a notebook file as a dict, and back, the way the
  release writes ``notebooks/``.
* :func:`read_notebook`: the one reader of notebook *bytes* someone else wrote (a student's
  file, an upload): the notebook, or the reason it is none.
* :class:`Cell`: a view of one cell: its :attr:`~Cell.role` (``answer``, ``grade``,
  ``locked``, or its plain cell type), grade id, points, flags and source as one string.
* :func:`grade_ids`: the nbgrader grade ids of a notebook's cells, in order.
* :func:`region_lines`, :func:`visible_lines`: what is inside the solution or
  hidden-test regions of a source, and what is outside all of them.
* :func:`secret_lines`: the one rule for the lines that must never reach students or
  feedback (see there for the rule and why).

Examples
--------
>>> nb = {"cells": [
...     {"cell_type": "markdown", "metadata": {}, "source": "**Exercise 1 (1 point)**"},
...     {"cell_type": "code", "metadata": {"nbgrader": {"grade_id": "q-one", "solution": True}},
...      "source": ["q0 = None\\n", "### BEGIN SOLUTION\\n", 'q0 = "b"\\n', "### END SOLUTION"]},
...     {"cell_type": "code", "metadata": {"nbgrader": {"grade_id": "test-one", "grade": True,
...                                                     "locked": True, "points": 1}},
...      "source": "check(q0)\\n### BEGIN HIDDEN TESTS\\nassert q0 == 'b'\\n### END HIDDEN TESTS"}]}
>>> [(c.role, c.grade_id, c.points) for c in cells(nb)]
[('markdown', None, 0.0), ('answer', 'q-one', 0.0), ('grade', 'test-one', 1.0)]
>>> solution_lines(nb), hidden_test_lines(nb)
(['q0 = "b"'], ["assert q0 == 'b'"])
>>> secret_lines(nb)
["assert q0 == 'b'", 'q0 = "b"']
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Iterable, Mapping

__all__ = ["ASSIGNMENT", "SOLUTION", "HIDDEN", "MARKERS", "ANSWER", "GRADE", "LOCKED",
           "load", "write", "read_notebook", "Cell", "cells", "grade_ids", "find", "cell_label", "region_lines",
           "visible_lines", "solution_lines", "hidden_test_lines", "is_distinctive",
           "secret_lines", "python_source"]

#: The nbgrader assignment of the course (also its course id and its folder names).
ASSIGNMENT = "lecture5"

#: Kinds of marked regions, and their delimiters as nbgrader matches them (anywhere in a line).
SOLUTION = "solution"
HIDDEN = "hidden"
MARKERS = {SOLUTION: ("BEGIN SOLUTION", "END SOLUTION"),
           HIDDEN: ("BEGIN HIDDEN TESTS", "END HIDDEN TESTS")}

#: Roles of nbgrader cells (a cell with none of them has its cell type as role).
ANSWER = "answer"
GRADE = "grade"
LOCKED = "locked"


def load(path) -> dict:
    """A notebook file as a plain dict (its JSON)."""
    return json.loads(Path(path).read_text(encoding="utf-8"))


def write(nb: Mapping, dest) -> None:
    """Write ``nb`` as the release writes ``notebooks/``: indent 1, sorted keys, UTF-8, final newline.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     write({"cells": [], "nbformat": 4}, Path(tmp) / "a.ipynb")
    ...     print((Path(tmp) / "a.ipynb").read_text(), end="")
    ...     print(load(Path(tmp) / "a.ipynb"))
    {
     "cells": [],
     "nbformat": 4
    }
    {'cells': [], 'nbformat': 4}
    """
    Path(dest).write_text(json.dumps(nb, indent=1, sort_keys=True, ensure_ascii=False) + "\n",
                          encoding="utf-8")


def read_notebook(data: bytes):
    """Parse notebook bytes: ``(nb, None)``, or ``(None, why it is not a notebook)``.

    ``nb`` is an nbformat ``NotebookNode`` (a dict) of format 4. The reason completes a
    sentence that starts with the file's name (``05_bellman.ipynb is not a notebook
    (invalid JSON)``); the hand-in and the grader's intake both say it that way.

    Examples
    --------
    >>> nb, why = read_notebook(b'{"cells": [], "metadata": {}, "nbformat": 4, "nbformat_minor": 5}')
    >>> nb["cells"], why
    ([], None)
    >>> read_notebook(b""), read_notebook(b"{ not json"), read_notebook(b'{"a": 1}')
    ((None, 'is empty'), (None, 'is not a notebook (invalid JSON)'), (None, 'is not a notebook (JSON without notebook cells)'))
    """
    import nbformat

    if not data.strip():
        return None, "is empty"
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return None, "is not a notebook (not UTF-8 text)"
    try:
        raw = json.loads(text)
    except json.JSONDecodeError:
        return None, "is not a notebook (invalid JSON)"
    if not isinstance(raw, dict) or not isinstance(raw.get("cells"), list):
        return None, "is not a notebook (JSON without notebook cells)"
    try:
        nb = nbformat.reads(text, as_version=4)
    except Exception as exc:  # noqa: BLE001 - any failure of nbformat is a reason, never a crash
        return None, f"is not a notebook ({type(exc).__name__})"
    return nb, None


def _text(source) -> str:
    return source if isinstance(source, str) else "".join(source or [])


class Cell:
    """A read-only view of one notebook cell (a dict or an nbformat ``NotebookNode``).

    ``raw`` is the cell itself, for callers that change it.

    Examples
    --------
    >>> c = Cell({"cell_type": "code", "source": ["x = 1\\n", "y = 2"],
    ...           "metadata": {"nbgrader": {"grade": True, "grade_id": "test-x", "points": 2}}})
    >>> c.role, c.grade_id, c.points, c.is_grade, c.is_solution, c.is_locked
    ('grade', 'test-x', 2.0, True, False, True)
    >>> c.source
    'x = 1\\ny = 2'
    >>> Cell({"cell_type": "code", "source": "", "metadata": {"nbgrader": None}}).role
    'code'
    """

    __slots__ = ("raw",)

    def __init__(self, raw: Mapping):
        self.raw = raw

    def __repr__(self) -> str:
        return f"Cell({self.role}, {self.grade_id!r})"

    @property
    def nbgrader(self) -> dict:
        """The cell's nbgrader metadata, ``{}`` if it has none."""
        return (self.raw.get("metadata") or {}).get("nbgrader") or {}

    @property
    def cell_type(self) -> str:
        return self.raw.get("cell_type", "")

    @property
    def source(self) -> str:
        """The source as one string (notebook files may store it as a list of lines)."""
        return _text(self.raw.get("source", ""))

    @property
    def grade_id(self) -> str | None:
        return self.nbgrader.get("grade_id") or None

    @property
    def points(self) -> float:
        return float(self.nbgrader.get("points") or 0)

    @property
    def is_solution(self) -> bool:
        return bool(self.nbgrader.get("solution"))

    @property
    def is_grade(self) -> bool:
        return bool(self.nbgrader.get("grade"))

    @property
    def is_locked(self) -> bool:
        """Locked as nbgrader means it (its source is restored from the master): a grade cell
        that is not an answer, or a cell marked read-only."""
        if self.is_solution:
            return False
        return self.is_grade or bool(self.nbgrader.get("locked"))

    @property
    def role(self) -> str:
        """``answer`` (a solution cell), ``grade`` (a test cell that is not an answer),
        ``locked`` (read-only), else the plain cell type (``markdown``, ``code``, ``raw``)."""
        if self.is_solution:
            return ANSWER
        if self.is_grade:
            return GRADE
        if self.is_locked:
            return LOCKED
        return self.cell_type

    def label(self, index: int) -> str:
        """The grade id, else ``#index`` (the cell's position): how the grader names a cell."""
        return self.grade_id or f"#{index}"

    def lines(self, kind: str) -> list[str]:
        """The lines inside this cell's regions of ``kind`` (:data:`SOLUTION` or :data:`HIDDEN`)."""
        return region_lines(self.source, kind)


def cells(nb: Mapping) -> list[Cell]:
    """Every cell of ``nb`` as a :class:`Cell`."""
    return [Cell(c) for c in nb.get("cells", [])]


def grade_ids(nb: Mapping, roles: Iterable[str] | None = None) -> list[str]:
    """The grade ids of ``nb``'s cells in cell order; only of cells whose role is in ``roles``.

    The one extraction of grade ids: the chapter manifest, the chapter matcher and the tests
    ask it.

    Examples
    --------
    >>> nb = {"cells": [{"cell_type": "markdown", "source": ""},
    ...     {"cell_type": "code", "source": "", "metadata": {"nbgrader": {"grade_id": "ex-1", "solution": True}}},
    ...     {"cell_type": "code", "source": "", "metadata": {"nbgrader": {"grade_id": "test-1", "grade": True}}}]}
    >>> grade_ids(nb), grade_ids(nb, roles=[ANSWER])
    (['ex-1', 'test-1'], ['ex-1'])
    """
    wanted = None if roles is None else set(roles)
    return [c.grade_id for c in cells(nb) if c.grade_id and (wanted is None or c.role in wanted)]


def find(nb: Mapping, grade_id: str) -> Cell:
    """The cell of ``nb`` with ``grade_id``; ``KeyError`` if there is none."""
    for cell in cells(nb):
        if cell.grade_id == grade_id:
            return cell
    raise KeyError(grade_id)


def cell_label(cell: Mapping, index: int) -> str:
    """``ex-return`` for an nbgrader cell, else ``#7`` (the cell's position)."""
    return Cell(cell).label(index)


def _split(source: str):
    """``(kind, line)`` for every line of ``source``; kind None outside regions; markers dropped."""
    kind = None
    for line in _text(source).splitlines():
        begins = [k for k, (begin, _) in MARKERS.items() if begin in line]
        if begins:
            kind = begins[0]
        elif any(end in line for _, end in MARKERS.values()):
            kind = None
        else:
            yield kind, line


def region_lines(source, kind: str) -> list[str]:
    """The lines between the ``kind`` markers of ``source`` (markers excluded).

    Examples
    --------
    >>> region_lines("def f():\\n    ### BEGIN SOLUTION\\n    return 1\\n    ### END SOLUTION", SOLUTION)
    ['    return 1']
    >>> region_lines("check(x)\\n### BEGIN HIDDEN TESTS\\nassert x == 2\\n### END HIDDEN TESTS", HIDDEN)
    ['assert x == 2']
    """
    if kind not in MARKERS:
        raise ValueError(f"unknown region kind {kind!r}; expected one of {sorted(MARKERS)}")
    return [line for k, line in _split(source) if k == kind]


def visible_lines(source) -> list[str]:
    """The lines of ``source`` outside every marked region: what a student's version keeps.

    >>> visible_lines("x = None\\n### BEGIN SOLUTION\\nx = 3\\n### END SOLUTION\\ncheck(x)")
    ['x = None', 'check(x)']
    """
    return [line for k, line in _split(source) if k is None]


def _notebook(nb_or_path) -> Mapping:
    return nb_or_path if isinstance(nb_or_path, Mapping) else load(nb_or_path)


def solution_lines(nb_or_path) -> list[str]:
    """Lines between ``### BEGIN SOLUTION`` and ``### END SOLUTION`` in a master (every cell)."""
    return [ln for c in cells(_notebook(nb_or_path)) for ln in c.lines(SOLUTION)]


def hidden_test_lines(nb_or_path) -> list[str]:
    """Lines between ``### BEGIN HIDDEN TESTS`` and ``### END HIDDEN TESTS`` in a master."""
    return [ln for c in cells(_notebook(nb_or_path)) for ln in c.lines(HIDDEN)]


_LITERAL = re.compile(r"[0-9'\"]")


def is_distinctive(line: str) -> bool:
    """Whether a (stripped) line means something on its own: 10 characters or more, or
    5 or more holding a literal (a digit or a quote), which is how short answers look.

    Examples
    --------
    >>> [is_distinctive(s) for s in ('q0 = "b"', "V_B = 1.0", "return total", "else:", "return G", "x=1")]
    [True, True, True, False, False, False]
    """
    return len(line) >= 10 or (len(line) >= 5 and bool(_LITERAL.search(line)))


def secret_lines(nb_or_path, kinds: Iterable[str] = (SOLUTION, HIDDEN),
                 visible: Iterable[str] = ()) -> list[str]:
    """The distinctive lines of a master's ``kinds`` regions: what must never reach students.

    The one rule, used by the release check (:func:`lecture5.course.check`, solution and
    hidden-test regions) and by the feedback scrubber and leak check
    (:mod:`lecture5.grading.execute`, hidden-test regions only). A line, stripped, is secret
    if it is

    * in a region of one of ``kinds``, not empty and not a comment (``#``);
    * not visible anyway: not a line of the master outside every marked region, and not
      one of ``visible`` (for example the lines of the released student version);
    * distinctive (:func:`is_distinctive`): 10 characters or more, or 5 or more with a
      digit or a quote.

    Why this threshold: hand answers and quiz choices are short literals (``q0 = "b"``,
    ``V_B = 1.0``, ``G = 0.0``, 7 to 9 characters) and they are what must not leak, so a
    length cut-off alone (the release check used to take 12) misses them. Short lines
    without a literal (``else:``, ``break``, ``return G``, ``lo = mid``) are code any
    student or traceback writes: they give nothing away, and counting them would only
    raise false alarms.

    Returns the lines longest first (then alphabetically), so that a scrubber matches
    the longest quote first.

    Examples
    --------
    >>> nb = {"cells": [{"cell_type": "code", "metadata": {}, "source":
    ...     "G = None\\n### BEGIN SOLUTION\\nG = 0.0\\nreturn G\\n# a comment of the solution\\n"
    ...     "G = None\\n### END SOLUTION\\n### BEGIN HIDDEN TESTS\\nassert abs(G) < 1e-9\\n### END HIDDEN TESTS"}]}
    >>> secret_lines(nb)
    ['assert abs(G) < 1e-9', 'G = 0.0']
    >>> secret_lines(nb, kinds=[HIDDEN], visible=["assert abs(G) < 1e-9"])
    []
    """
    nb = _notebook(nb_or_path)
    shown = {ln.strip() for ln in visible}
    candidates = set()
    for cell in cells(nb):
        shown |= {ln.strip() for ln in visible_lines(cell.source)}
        for kind in kinds:
            candidates |= {ln.strip() for ln in cell.lines(kind)}
    secret = {ln for ln in candidates - shown if ln and not ln.startswith("#") and is_distinctive(ln)}
    return sorted(secret, key=lambda ln: (-len(ln), ln))


def python_source(source) -> str:
    r"""A cell's source as plain Python: IPython's magics turned into calls, as a kernel runs it.

    Examples
    --------
    >>> python_source("%matplotlib inline\nx = 1")
    "get_ipython().run_line_magic('matplotlib', 'inline')\nx = 1\n"
    """
    source = _text(source)
    try:
        from IPython.core.inputtransformer2 import TransformerManager
    except ImportError:  # pragma: no cover — IPython comes with every kernel
        return source
    return TransformerManager().transform_cell(source)

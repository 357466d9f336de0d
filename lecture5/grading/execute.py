"""nbgrader preprocessors of the grader: what happened while a notebook ran, and clean feedback.

* :class:`GradingExecute` is the lead's :class:`~lecture5.grading.integrity.IntegrityExecute`
  (grade cells must print their completion marker) plus bookkeeping: it remembers which
  cell was running when the kernel died, which cells timed out, caps the bytes of output
  kept per cell (a student who prints a gigabyte must not take the grader down), and
  stops a notebook that overruns its total time budget. Everything it notices goes into
  :data:`EVENTS`, which the worker turns into named problems.
* :class:`ScrubHiddenTests` runs in ``generate_feedback`` after nbgrader's
  ``ClearHiddenTests``: it blanks every output line (tracebacks included, which
  ClearHiddenTests leaves alone) that quotes a hidden-test line of the master, and
  :func:`leaked_lines` is the last look at a feedback page before it is handed out. Both
  take the secret lines of the one rule, :func:`lecture5.notebook.secret_lines`, on the
  master's hidden-test regions.
"""

from __future__ import annotations

import html
import re
import time
from pathlib import Path

from nbclient.exceptions import CellTimeoutError, DeadKernelError
from nbformat.notebooknode import NotebookNode
from nbgrader.preprocessors import NbGraderPreprocessor
from traitlets import Integer, Unicode

from ..notebook import HIDDEN, cell_label, cells, load, secret_lines
from .integrity import MARKER_PREFIX, IntegrityExecute

__all__ = ["GradingExecute", "ScrubHiddenTests", "EVENTS", "leaked_lines", "ANSI"]

#: What the last notebook run did: dicts with ``kind`` (timeout, died, unresponsive,
#: output, budget) and ``cell``. Reset at the start of every notebook.
EVENTS: list[dict] = []
_CURRENT: dict = {}

ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


class GradingExecute(IntegrityExecute):
    """nbgrader's Execute with the integrity marker, an output cap and an event log."""

    max_output_bytes = Integer(
        2_000_000, help="output bytes kept per cell; the rest is dropped with a note").tag(config=True)
    notebook_budget = Integer(
        300, help="seconds one notebook may run in total; later cells are not run").tag(config=True)

    def preprocess(self, nb, resources=None, km=None):
        EVENTS.clear()
        _CURRENT.clear()
        self._started = time.monotonic()
        self._budget_spent = False
        try:
            return super().preprocess(nb, resources, km)
        except DeadKernelError:
            EVENTS.append({"kind": "died", "cell": _CURRENT.get("label"),
                           "exit": _CURRENT.get("exit", self._exit_status())})
            raise
        except CellTimeoutError:
            EVENTS.append({"kind": "unresponsive", "cell": _CURRENT.get("label")})
            raise

    async def _async_check_alive(self):
        try:
            await super()._async_check_alive()
        except DeadKernelError:
            _CURRENT["exit"] = self._exit_status()
            raise

    def _exit_status(self):
        try:
            proc = self.km.provisioner.process
            return proc.poll() if proc is not None else None
        except Exception:  # noqa: BLE001 — best effort only
            return None

    def preprocess_cell(self, cell, resources, index):
        _CURRENT.update(index=index, label=cell_label(cell, index))
        self._cell_bytes = 0
        self._cell_truncated = False
        if cell.cell_type == "code" and cell.source.strip() and self._over_budget():
            cell.outputs = [NotebookNode(
                output_type="error", ename="NotRun",
                evalue=f"not run: the notebook used up its {self.notebook_budget} s time budget",
                traceback=[f"NotRun: the notebook used up its {self.notebook_budget} s time budget"])]
            return cell, resources
        return super().preprocess_cell(cell, resources, index)

    def note_tampering(self, label, what: str) -> None:
        """What the guard found (see IntegrityExecute) becomes a named problem."""
        super().note_tampering(label, what)
        EVENTS.append({"kind": "tamper", "cell": label or _CURRENT.get("label"), "what": what})

    def reset_failed(self) -> None:
        """The integrity reset failed (see IntegrityExecute): a named problem."""
        super().reset_failed()
        EVENTS.append({"kind": "reset-failed", "cell": _CURRENT.get("label")})

    def _over_budget(self) -> bool:
        if time.monotonic() - self._started <= self.notebook_budget:
            return False
        if not self._budget_spent:
            self._budget_spent = True
            EVENTS.append({"kind": "budget", "cell": _CURRENT.get("label")})
        return True

    async def _async_handle_timeout(self, timeout, cell=None):
        EVENTS.append({"kind": "timeout", "cell": _CURRENT.get("label")})
        return await super()._async_handle_timeout(timeout, cell)

    def output(self, outs, msg, display_id, cell_index):
        size = _content_size(msg.get("content", {}))
        if self._cell_bytes + size > self.max_output_bytes:
            if not self._cell_truncated:
                self._cell_truncated = True
                EVENTS.append({"kind": "output", "cell": _CURRENT.get("label")})
                note = NotebookNode(output_type="stream", name="stderr", text=(
                    f"\n[output truncated by the grader: this cell printed more than "
                    f"{self.max_output_bytes:,} bytes]\n"))
                outs.append(note)
            return None
        self._cell_bytes += size
        return super().output(outs, msg, display_id, cell_index)


def _content_size(content) -> int:
    total = 0
    stack = [content]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            total += len(item)
        elif isinstance(item, dict):
            stack.extend(item.values())
        elif isinstance(item, list):
            stack.extend(item)
    return total


def _secret_set(master_path: Path, released_path: Path | None) -> list[str]:
    """The hidden-test lines of the master worth hiding, longest first: the secret-line rule
    of :func:`lecture5.notebook.secret_lines` on the hidden-test regions, with the lines of
    the released student version (``released_path``, if there) counted as visible."""
    visible = []
    if released_path and Path(released_path).exists():
        visible = [ln for cell in cells(load(released_path)) for ln in cell.source.splitlines()]
    return secret_lines(master_path, kinds=[HIDDEN], visible=visible)


_PREFIX = re.compile(r"^\s*(?:-+>|->)?\s*\d*\s?")


def _quotes_secret(line: str, secret: list[str]) -> bool:
    plain = ANSI.sub("", line)
    if MARKER_PREFIX in plain or "HIDDEN TESTS" in plain:
        return True  # the completion marker or a hidden-test delimiter, e.g. printed from In[...]
    core = _PREFIX.sub("", plain, count=1).strip()
    if not core:
        return False
    for s in secret:
        if s in plain or (len(core) >= 6 and core in s and len(core) >= 0.6 * len(s)):
            return True
    return False


def scrub_text(text: str, secret: list[str]) -> tuple[str, int]:
    """Replace every line of ``text`` that quotes a secret line; return (text, count)."""
    out, n = [], 0
    for line in text.split("\n"):
        if _quotes_secret(line, secret):
            out.append("[hidden test line]")
            n += 1
        else:
            out.append(line)
    return "\n".join(out), n


class ScrubHiddenTests(NbGraderPreprocessor):
    """Blank every output line that quotes a hidden test of the master (feedback only)."""

    source_dir = Unicode("", help="folder of the masters (source/<assignment>)").tag(config=True)
    release_dir = Unicode("", help="folder of the released student notebooks").tag(config=True)

    def preprocess(self, nb, resources):
        notebook = resources.get("nbgrader", {}).get("notebook")
        master = Path(self.source_dir) / f"{notebook}.ipynb"
        self._secret = _secret_set(master, Path(self.release_dir) / f"{notebook}.ipynb") \
            if master.exists() else []
        self.scrubbed = 0
        return super().preprocess(nb, resources)

    def preprocess_cell(self, cell, resources, index):
        if cell.cell_type != "code" or not self._secret:
            return cell, resources
        for out in cell.get("outputs", []):
            if out.output_type == "stream":
                out.text, n = scrub_text(out.text, self._secret)
                self.scrubbed += n
            elif out.output_type == "error":
                out.evalue, n = scrub_text(out.evalue, self._secret)
                tb = []
                for entry in out.traceback:
                    entry, m = scrub_text(entry, self._secret)
                    n += m
                    tb.append(entry)
                out.traceback = tb
                self.scrubbed += n
            elif out.output_type in ("execute_result", "display_data"):
                for mime, value in list(out.get("data", {}).items()):
                    if isinstance(value, str) and mime.startswith("text/"):
                        out.data[mime], n = scrub_text(value, self._secret)
                        self.scrubbed += n
        return cell, resources


_TAG = re.compile(r"<[^>]+>")
_TOKEN = re.compile(r"\w+|[^\w\s]")


def _quoted(line: str) -> re.Pattern:
    """``line`` as a pattern that allows any whitespace between its tokens and, where it
    starts or ends with a name or number, no word character glued to it (so that the
    secret ``n = 3`` is not found in ``min=3``)."""
    pattern = r"\s*".join(re.escape(t) for t in _TOKEN.findall(line))
    if re.match(r"\w", line):
        pattern = r"(?<!\w)" + pattern
    if re.search(r"\w$", line):
        pattern += r"(?!\w)"
    return re.compile(pattern)


def leaked_lines(html_text: str, master_path: Path, released_path: Path | None = None) -> list[str]:
    """Hidden-test lines of ``master_path`` (the secret lines the scrubber hides) quoted in a
    feedback HTML page, whatever the whitespace between their tokens.

    Examples
    --------
    >>> import json, tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     master = Path(tmp) / "m.ipynb"
    ...     _ = master.write_text(json.dumps({"cells": [{"cell_type": "code", "metadata": {},
    ...         "source": "check(x)\\n### BEGIN HIDDEN TESTS\\n_n = 3\\nassert x == 2 * _n\\n### END HIDDEN TESTS"}]}))
    ...     print(leaked_lines("<pre>assert x==2*_n</pre>", master), leaked_lines("<p>_n = 35</p>", master))
    ['assert x == 2 * _n'] []
    """
    secret = _secret_set(master_path, released_path)
    text = html.unescape(_TAG.sub("", html_text))
    return [s for s in secret if _quoted(s).search(text)]

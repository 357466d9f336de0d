"""nbgrader preprocessors of the grader: grade cells judged in the grader, bookkeeping, clean feedback.

* :class:`GradingExecute` is nbgrader's Execute with one change of substance: a grade cell
  is never sent to the student's kernel. The grader runs it in its own process
  (:func:`lecture5.grading.judge.run_grade_cell`), with the student's names fetched from
  the kernel as plain data and the student's functions as proxies whose calls run in the
  kernel, each request with the cell timeout (an endless loop is interrupted). The
  cell's outcome becomes its outputs, which nbgrader scores as usual. Around that it
  keeps books: which cell was running when the kernel died, which cells timed out, the
  bytes of output kept per cell (a student who prints a gigabyte must not take the grader
  down), and the notebook's total time budget. Everything it notices goes into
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
from queue import Empty

from nbclient.exceptions import CellTimeoutError, DeadKernelError
from nbclient.util import ensure_async, run_sync
from nbformat.notebooknode import NotebookNode, from_dict
from nbgrader.preprocessors import Execute, NbGraderPreprocessor
from traitlets import Integer, Unicode

from ..notebook import GRADE, HIDDEN, Cell, cell_label, cells, load, secret_lines
from . import bridge, hidden, judge, scan, wire

__all__ = ["GradingExecute", "ScrubHiddenTests", "EVENTS", "leaked_lines", "ANSI"]

#: What the last notebook run did: dicts with ``kind`` (timeout, died, unresponsive,
#: output, budget) and ``cell``. Reset at the start of every notebook.
EVENTS: list[dict] = []
_CURRENT: dict = {}

ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


class GradingExecute(Execute):
    """nbgrader's Execute, with grade cells judged in the grader, an output cap and an event log."""

    master_dir = Unicode(
        "", help="folder of the master notebooks (source/<assignment>); their cells say which "
                 "names a grade cell takes from the student and which imports it does again").tag(config=True)
    max_output_bytes = Integer(
        2_000_000, help="output bytes kept per cell; the rest is dropped with a note").tag(config=True)
    notebook_budget = Integer(
        300, help="seconds one notebook may run in total; later cells are not run").tag(config=True)

    def preprocess(self, nb, resources=None, km=None):
        EVENTS.clear()
        _CURRENT.clear()
        self._started = time.monotonic()
        self._budget_spent = False
        master = self._master(nb, resources or {})
        # Only the master's own grade cells run here, and only as the master has them: a cell of the
        # submission that merely claims to be a grade cell is student code and goes to the kernel.
        self._sources = {} if master is None else {
            c.grade_id: c.source for c in cells(master) if c.cell_type == "code" and c.role == GRADE}
        self._specs = {} if master is None else judge.grade_cell_specs(master)
        hidden.begin_notebook(scan.course_answer_uses(nb, master) if master is not None else {})
        try:
            return super().preprocess(nb, resources, km)
        except DeadKernelError:
            EVENTS.append({"kind": "died", "cell": _CURRENT.get("label"),
                           "exit": _CURRENT.get("exit", self._exit_status())})
            raise
        except CellTimeoutError:
            EVENTS.append({"kind": "unresponsive", "cell": _CURRENT.get("label")})
            raise
        finally:
            hidden.begin_notebook()

    def _master(self, nb, resources) -> dict:
        name = (resources.get("nbgrader") or {}).get("notebook")
        path = Path(self.master_dir) / f"{name}.ipynb" if self.master_dir and name else None
        if path is not None and path.exists():
            return load(path)
        self.log.warning("no master for %s in %r: its grade cells cannot be judged", name, self.master_dir)
        return None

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
        if cell.cell_type == "code" and Cell(cell).role == GRADE:
            if Cell(cell).grade_id in self._sources:
                return self._grade_cell(cell, resources, index)
            if not self._sources:
                cell.outputs = [from_dict({"output_type": "error", "ename": "NoMaster", "evalue": (
                    "the grader has no master for this notebook"), "traceback": ["NoMaster"]})]
                return cell, resources
        return super().preprocess_cell(cell, resources, index)

    # -- grade cells, judged here ------------------------------------------------------------
    def _grade_cell(self, cell, resources, index):
        label = cell_label(cell, index)
        source = self._sources[Cell(cell).grade_id]
        spec = self._specs.get(label) or {"imports": [], "names": []}
        try:
            student = judge.fetch(spec["names"], self.kernel_request)
        except judge.KernelError as exc:
            student = {}
            self.log.warning("grade cell %s: %s", label, exc)
        result = judge.run_grade_cell(source, spec["imports"], student, label, fatal=(DeadKernelError,))
        outputs = []
        for out in result.outputs():
            if not self._within_cap(_content_size(out), outputs):
                if out["output_type"] == "error":
                    outputs.append(from_dict(out))
                break
            outputs.append(from_dict(out))
        cell.outputs = outputs
        cell.execution_count = None
        return cell, resources

    def kernel_request(self, payload: dict) -> dict:
        """Send one request to the kernel's bridge (:mod:`lecture5.grading.bridge`); its reply as a dict.

        The request is an empty execute request with one ``user_expressions`` entry, which
        IPython evaluates without any input transformer. It waits at most the cell timeout,
        then interrupts the kernel once; the reply is JSON text, read as plain data.
        """
        if self.kc is None:
            raise judge.KernelError("no kernel")
        expression = bridge.EXPRESSION.format(request=repr(wire.dumps(payload)))
        msg_id = self.kc.execute("", silent=True, store_history=False, user_expressions={"r": expression})
        reply = self._wait_request(msg_id, self._get_timeout(None))
        result = (reply.get("content", {}).get("user_expressions") or {}).get("r") or {}
        if result.get("status") != "ok":
            raise judge.KernelError(f"the kernel could not answer: {str(result.get('ename'))[:100]}: "
                                    f"{str(result.get('evalue'))[:300]}")
        text = result.get("data", {}).get("text/plain", "")
        try:
            data = wire.loads(text)
        except (ValueError, wire.WireError) as exc:
            raise judge.KernelError(f"the kernel's answer is not plain data ({exc})") from None
        if not isinstance(data, dict):
            raise judge.KernelError("the kernel's answer is not plain data")
        if "fault" in data:
            raise judge.KernelError(f"the kernel could not answer: {str(data['fault'])[:300]}")
        return data

    async def _async_wait_request(self, msg_id, timeout):
        deadline = time.monotonic() + (timeout or 30)
        interrupted = False
        while True:
            try:
                msg = await ensure_async(self.kc.shell_channel.get_msg(timeout=self.shell_timeout_interval))
            except Empty:
                await self._async_check_alive()
                if time.monotonic() > deadline:
                    if interrupted:
                        EVENTS.append({"kind": "unresponsive", "cell": _CURRENT.get("label")})
                        raise judge.KernelError("the kernel did not answer, even after an interrupt")
                    EVENTS.append({"kind": "timeout", "cell": _CURRENT.get("label")})
                    await ensure_async(self.km.interrupt_kernel())
                    interrupted = True
                    deadline = time.monotonic() + 10
                continue
            if msg["parent_header"].get("msg_id") == msg_id:
                return msg

    _wait_request = run_sync(_async_wait_request)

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

    def _within_cap(self, size: int, outs: list) -> bool:
        """Count ``size`` bytes of one output against the cell's cap; past the cap, append the
        truncation note once (and log it) and return False."""
        if self._cell_bytes + size <= self.max_output_bytes:
            self._cell_bytes += size
            return True
        if not self._cell_truncated:
            self._cell_truncated = True
            EVENTS.append({"kind": "output", "cell": _CURRENT.get("label")})
            outs.append(NotebookNode(output_type="stream", name="stderr", text=(
                f"\n[output truncated by the grader: this cell printed more than "
                f"{self.max_output_bytes:,} bytes]\n")))
        return False

    def output(self, outs, msg, display_id, cell_index):
        if not self._within_cap(_content_size(msg.get("content", {})), outs):
            return None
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
    if "HIDDEN TESTS" in plain:
        return True  # a hidden-test delimiter, e.g. printed from In[...]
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
    return [s for s in secret if _is_quoted(s, text)]


def _is_quoted(line: str, text: str) -> bool:
    """``_quoted(line).search(text)``, found faster: a quote starts with the line's first token and holds
    every token verbatim, so the pattern is tried only where the first token stands, and not at all if
    the longest token is missing (the page's inline stylesheet alone is some 200 kB of text, which a
    pattern opening with a look-behind scans position by position)."""
    tokens = _TOKEN.findall(line)
    if not tokens:
        return bool(_quoted(line).search(text))
    if max(tokens, key=len) not in text:
        return False
    pattern, first = _quoted(line), tokens[0]
    at = text.find(first)
    while at >= 0:
        if pattern.match(text, at):
            return True
        at = text.find(first, at + 1)
    return False

"""Grade cells that answer cells cannot reach: the grader's side of the guard.

nbgrader gives a code grade cell full points when its output holds no error, and it
runs every cell, student cells and grade cells alike, in one kernel. Left alone,
student code can reach the grade cells: rewrite them with an IPython input
transformer, patch the self-checks or numpy, shadow the builtins that hidden tests
call, or, from inside a tested function, walk up to the test's frame and change its
expected values. :class:`IntegrityExecute` takes those away; it talks to the kernel
only out of band (``user_expressions``, which no input transformer rewrites):

* before the first cell it installs :mod:`lecture5.grading.guard` in the kernel,
  which takes its snapshot before any student code runs;
* after every other code cell it asks the guard to put back what the cell changed
  (lecture5's and numpy's modules, the builtins, ``sys``, IPython) and notes what
  that was, with the cell's label, for the TA (:meth:`IntegrityExecute.note_tampering`);
* each grade cell runs through a one-shot runner of the guard, in a namespace the
  guard builds from the master: the builtins of the snapshot, the master's own import
  lines done again, and only the student's names the cell uses, with every call into
  student code on a thread of its own (see the guard's docstring);
* before each grade cell, IPython's input and AST transformers are put back to their
  defaults, and the cell must print a fresh random marker, which only the runner
  prints once the cell ran clean; a cell without it gets an ``IntegrityError``, which
  nbgrader scores as 0.

The static scan (:mod:`lecture5.grading.scan`) and the sandbox are the other layers
(see docs/ta-guide.md, "Trust model").
"""

from __future__ import annotations

import ast
import json
import secrets
from pathlib import Path

from nbformat.notebooknode import NotebookNode
from nbgrader.preprocessors import Execute
from traitlets import Unicode

from ..notebook import GRADE, Cell, cell_label, cells, load, python_source
from . import guard

__all__ = ["IntegrityExecute", "MARKER_PREFIX", "grade_cell_specs", "cell_bindings"]

MARKER_PREFIX = "L5-GRADE-CELL-COMPLETED-"


class IntegrityExecute(Execute):
    """nbgrader's :class:`~nbgrader.preprocessors.Execute`, with grade cells run by the guard."""

    master_dir = Unicode(
        "", help="folder of the master notebooks (source/<assignment>); their cells say which "
                 "names a grade cell takes from the student and which imports it does again").tag(config=True)

    def preprocess(self, nb, resources=None, km=None):
        self._token = None
        self._specs = grade_cell_specs(self._master(nb, resources or {}))
        return super().preprocess(nb, resources, km)

    def _master(self, nb, resources) -> dict:
        name = (resources.get("nbgrader") or {}).get("notebook")
        path = Path(self.master_dir) / f"{name}.ipynb" if self.master_dir and name else None
        if path is not None and path.exists():
            return load(path)
        self.log.warning("no master for %s in %r: grade cells take their names from the submission",
                         name, self.master_dir)
        return nb

    def preprocess_cell(self, cell, resources, index):
        if cell.cell_type != "code":
            return super().preprocess_cell(cell, resources, index)
        if self._token is None:
            self._install_guard()
        if Cell(cell).role == GRADE:
            return self._grade_cell(cell, resources, index)
        cell, resources = self._execute_checked(cell, resources, index)
        self._after(cell, index, self._piggybacked)
        return cell, resources

    def _execute_checked(self, cell, resources, index):
        """Run the cell (nbgrader's Execute) with the guard's check in the same request."""
        self._piggyback = guard.entry_expression(self._token, "check")
        self._piggybacked = None
        try:
            return super().preprocess_cell(cell, resources, index)
        finally:
            self._piggyback = None

    def _execute_with_check(self, execute):
        """``kc.execute`` that, for a plain cell, asks the guard's check in the same request.

        IPython evaluates ``user_expressions`` after the cell's code, without any input
        transformer: the same as a request of its own, one round trip fewer. The reply
        reaches :meth:`_cell_executed`; a cell that failed gets no user_expressions and is
        checked on its own.
        """
        def run(code, *args, **kwargs):
            if self._piggyback and not kwargs.get("user_expressions"):
                kwargs["user_expressions"] = {"l5": self._piggyback}
            return execute(code, *args, **kwargs)

        return run

    def _cell_executed(self, cell=None, cell_index=None, execute_reply=None, **kwargs):
        content = (execute_reply or {}).get("content", {})
        result = (content.get("user_expressions") or {}).get("l5")
        self._piggybacked = self._value(result) if result else None

    # -- out of band ---------------------------------------------------------------------
    def out_of_band(self, expression: str):
        """Evaluate ``expression`` in the kernel without running any cell; its value, or None."""
        return self.out_of_band_many({"l5": expression}).get("l5")

    def out_of_band_many(self, expressions: dict) -> dict:
        """Evaluate several expressions in one request, in order; ``{key: value or None}``."""
        if self.kc is None:
            return {}
        msg_id = self.kc.execute("", silent=True, store_history=False, user_expressions=expressions)
        reply = self.wait_for_reply(msg_id)
        results = (reply or {}).get("content", {}).get("user_expressions", {}) or {}
        return {key: self._value(results.get(key, {})) for key in expressions}

    def _value(self, result: dict):
        if result.get("status") != "ok":
            self.log.warning("the grader's out-of-band request failed: %s: %s",
                             result.get("ename"), str(result.get("evalue"))[:200])
            return None
        try:
            return ast.literal_eval(result.get("data", {}).get("text/plain", ""))
        except (ValueError, SyntaxError):
            return None

    def _install_guard(self) -> None:
        self._token = secrets.token_hex(12)
        self._piggyback = None
        self.kc.execute = self._execute_with_check(self.kc.execute)
        self.on_cell_executed = self._cell_executed
        answer = self.out_of_band(guard.install_expression(self._token))
        try:
            ok = json.loads(answer).get("ok") if isinstance(answer, str) else False
        except ValueError:
            ok = False
        if not ok:
            self.note_tampering(None, "the grader could not install its guard in the kernel")

    def _guard_call(self, what: str, arg: str = ""):
        return self.out_of_band(guard.entry_expression(self._token, what, arg))

    def _after(self, cell, index, answer=None) -> None:
        """Ask the guard what the cell changed (it puts it back); note it for the TA."""
        if not isinstance(answer, str):
            answer = self._guard_call("check")
        try:
            found = json.loads(answer) if isinstance(answer, str) else None
        except ValueError:
            found = None
        if found is None:
            found = ["the grader could not reach its guard after this cell"]
        for what in found:
            self.note_tampering(cell_label(cell, index), what)

    def note_tampering(self, label, what: str) -> None:
        """Something the guard found; the TA grader turns it into a named problem."""
        self.log.warning("possible check tampering in cell %s: %s", label, what)

    # -- grade cells ---------------------------------------------------------------------
    def _grade_cell(self, cell, resources, index):
        marker = f"{MARKER_PREFIX}{secrets.token_hex(16)}-{index}"
        spec = dict(self._specs.get(cell_label(cell, index)) or _spec_of(cell.source, {}))
        spec["source"] = python_source(cell.source)
        spec["marker"] = marker
        # one request: transformers back to their defaults, then the grade cell's runner
        answers = self.out_of_band_many({
            "reset": _RESET_EXPRESSION,
            "prepare": guard.entry_expression(self._token, "prepare", json.dumps(spec))})
        if answers.get("reset") != "ok":
            self.reset_failed()
        runner = answers.get("prepare")
        original = cell.source
        if not (isinstance(runner, str) and runner.startswith("_l5_grade_cell_") and runner.isidentifier()):
            self.note_tampering(cell_label(cell, index), "the grader's guard did not answer as it should")
            runner = "raise SystemError('the grader could not prepare this grade cell')"
        else:
            runner = f"{runner}()"
        cell.source = runner
        try:
            cell, resources = self._execute_checked(cell, resources, index)
        finally:
            cell.source = original
        if not _strip_marker(cell, marker) and not _has_error(cell):
            cell.outputs.append(NotebookNode(
                output_type="error",
                ename="IntegrityError",
                evalue="this grade cell did not run to its end as written "
                       "(its code was changed or skipped at run time), so it earns no points",
                traceback=["IntegrityError: this grade cell did not run to its end as written"],
            ))
        self._after(cell, index, self._piggybacked)
        return cell, resources

    def reset_failed(self) -> None:
        """The kernel did not confirm the transformer reset (the TA grader names it)."""
        self.log.warning("the grader could not reset IPython's transformers")

    def reset_transformers(self) -> bool:
        """Put IPython's input and AST transformers back to their defaults, out of band.

        The request carries no code, only a ``user_expressions`` entry, which IPython
        evaluates with plain ``eval``: no transformer a student installed can rewrite
        it. Returns whether the kernel confirmed the reset.
        """
        ok = self.out_of_band(_RESET_EXPRESSION) == "ok"
        if not ok:
            self.reset_failed()
        return ok


_RESET_EXPRESSION = (
    "(lambda ip, m: (setattr(ip, 'input_transformer_manager', m.TransformerManager()), "
    "ip.input_transformers_post.clear(), ip.ast_transformers.clear(), 'ok')[-1])"
    "(__import__('IPython').get_ipython(), "
    "__import__('IPython.core.inputtransformer2', fromlist=['TransformerManager']))")


# -- what a grade cell takes from the notebook ---------------------------------------------

def cell_bindings(source: str) -> dict[str, str | None]:
    """The names a cell binds at its top level: ``name -> import line`` (or None for other bindings).

    Examples
    --------
    >>> cell_bindings("import numpy as np\\nfrom lecture5.checks import ch05\\nx, y = 1, 2\\ndef f(): z = 3")
    {'np': 'import numpy as np', 'ch05': 'from lecture5.checks import ch05', 'x': None, 'y': None, 'f': None}
    """
    try:
        tree = ast.parse(python_source(source))
    except SyntaxError:
        return {}
    out: dict[str, str | None] = {}
    for node in _top_level(tree.body):
        if isinstance(node, ast.Import):
            for alias in node.names:
                out[alias.asname or alias.name.split(".")[0]] = ast.unparse(ast.Import([alias]))
        elif isinstance(node, ast.ImportFrom):
            for alias in node.names:
                if alias.name != "*":
                    out[alias.asname or alias.name] = ast.unparse(
                        ast.ImportFrom(node.module, [alias], node.level))
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out[node.name] = None
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            out[node.id] = None
    return out


def _top_level(body):
    """Every node of a module body, without descending into functions, classes and lambdas."""
    stack = list(reversed(body))
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda,
                             ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)):
            continue
        stack.extend(reversed(list(ast.iter_child_nodes(node))))


def _loads(source: str) -> list[str]:
    try:
        tree = ast.parse(python_source(source))
    except SyntaxError:
        return []
    return sorted({n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)})


def _spec_of(source: str, bound: dict) -> dict:
    imports, imported, names = [], [], []
    for name in _loads(source):
        if name not in bound:
            continue
        if bound[name] is None:
            names.append(name)
            continue
        imported.append(name)
        if bound[name] not in imports:
            imports.append(bound[name])
    return {"imports": imports, "imported": imported, "names": names}


def grade_cell_specs(nb: dict) -> dict[str, dict]:
    """For each grade cell of a master, by grade id: the imports it does again, the names it copies.

    A name the grade cell uses is taken from the latest cell before it that binds it:
    the master's own import line if that cell imports it, the student's value otherwise.
    Names no earlier cell binds (builtins, the cell's own) are not taken from the notebook.
    """
    bound: dict[str, str | None] = {}
    specs = {}
    for index, cell in enumerate(cells(nb)):
        if cell.cell_type != "code":
            continue
        if cell.role == GRADE:
            specs[cell.label(index)] = _spec_of(cell.source, bound)
        else:
            bound.update(cell_bindings(cell.source))
    return specs


def _has_error(cell) -> bool:
    return any(out.output_type == "error" for out in cell.outputs)


def _strip_marker(cell, marker: str) -> bool:
    """Remove the marker line from the cell's stdout; return whether it was there."""
    found = False
    kept = []
    for out in cell.outputs:
        if out.output_type == "stream" and out.name == "stdout" and marker in out.text:
            found = True
            lines = [line for line in out.text.splitlines(keepends=True) if marker not in line]
            out.text = "".join(lines)
            if not out.text:
                continue
        kept.append(out)
    cell.outputs = kept
    return found

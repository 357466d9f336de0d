"""Grade cells must prove that they ran to their end.

nbgrader gives a code grade cell full points when its output holds no error.
Student code can turn that around: an IPython input transformer that rewrites
every later cell into ``pass`` makes every grade cell "pass" without running a
single assert. :class:`IntegrityExecute` closes that hole. For each grade cell
it appends a line that prints a fresh random marker, executes the cell, and
checks that the marker appeared in the cell's own output. If not, the cell
gets an ``IntegrityError`` output, which nbgrader scores as 0. The marker is
then removed again, so that students never see it in their feedback.

Before each grade cell it also puts IPython's input and AST transformers back
to their defaults, out of band (see :meth:`IntegrityExecute.reset_transformers`),
so a transformer cannot keep the marker line while dropping the asserts. Each
grade cell gets a marker of its own, so one seen in an earlier cell's input
history is of no use later.

This defeats transformers, AST transformers, and anything else that stops a
grade cell from running as written. It is one layer; the sandbox and the
grader's static scan for tampering are the others (see docs/ta-guide.md).
"""

from __future__ import annotations

import secrets

from nbformat.notebooknode import NotebookNode
from nbgrader import utils
from nbgrader.preprocessors import Execute

__all__ = ["IntegrityExecute", "MARKER_PREFIX"]

MARKER_PREFIX = "L5-GRADE-CELL-COMPLETED-"


class IntegrityExecute(Execute):
    """nbgrader's :class:`~nbgrader.preprocessors.Execute`, plus a completion marker for grade cells."""

    def preprocess_cell(self, cell, resources, index):
        if not (cell.cell_type == "code" and utils.is_grade(cell) and not utils.is_solution(cell)):
            return super().preprocess_cell(cell, resources, index)
        self.reset_transformers()
        marker = f"{MARKER_PREFIX}{secrets.token_hex(16)}-{index}"
        original = cell.source
        cell.source = f"{original}\n\nprint({marker!r})\n"
        try:
            cell, resources = super().preprocess_cell(cell, resources, index)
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
        return cell, resources


    def reset_transformers(self) -> bool:
        """Put IPython's input and AST transformers back to their defaults, out of band.

        The request carries no code, only a ``user_expressions`` entry, which IPython
        evaluates with plain ``eval``: no transformer a student installed can rewrite
        it. Returns whether the kernel confirmed the reset.
        """
        if self.kc is None:
            return False
        msg_id = self.kc.execute("", silent=True, store_history=False,
                                 user_expressions={"l5_reset": _RESET_EXPRESSION})
        reply = self.wait_for_reply(msg_id)
        result = ((reply or {}).get("content", {}).get("user_expressions", {}) or {}).get("l5_reset", {})
        return result.get("status") == "ok"


_RESET_EXPRESSION = (
    "(lambda ip, m: (setattr(ip, 'input_transformer_manager', m.TransformerManager()), "
    "ip.input_transformers_post.clear(), ip.ast_transformers.clear(), 'ok')[-1])"
    "(__import__('IPython').get_ipython(), "
    "__import__('IPython.core.inputtransformer2', fromlist=['TransformerManager']))")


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

"""The released notebooks, executed once per test session as a student first opens them.

Each blank student notebook runs top to bottom (answer cells still raise), with the text
matplotlib draws into figures recorded: figures are images, so their titles, labels and the
simulations' read-outs are printed after each cell into that cell's output, after a
``DRAWN`` marker. ``tests/notebooks/test_notebooks.py`` reads the errors of this run and
``test_no_early_answers.py`` what it shows, so each notebook is executed once for both.
"""

from __future__ import annotations

import functools

import nbformat
from lecture5 import course
from tests import zygote

DRAWN = "__l5_drawn__"

_RECORD_DRAWN_TEXT = f"""
import matplotlib.text as _mtext
_l5_drawn, _l5_draw = [], _mtext.Text.draw
def _l5_recording_draw(self, renderer, *args, **kwargs):
    if self.get_visible() and self.get_text():
        _l5_drawn.append(self.get_text())
    return _l5_draw(self, renderer, *args, **kwargs)
_mtext.Text.draw = _l5_recording_draw
def _l5_report(result):
    if _l5_drawn:
        print("{DRAWN}" + " | ".join(_l5_drawn))
        _l5_drawn.clear()
get_ipython().events.register("post_run_cell", _l5_report)
"""


@functools.cache
def executed_student(stem: str):
    """``notebooks/<stem>.ipynb`` executed blank (errors allowed), widget state kept.

    Callers that change the result must copy it first (``copy.deepcopy``): it is shared.
    """
    nb = nbformat.read(course.NOTEBOOKS / f"{stem}.ipynb", as_version=4)
    nb.cells.insert(0, nbformat.v4.new_code_cell(_RECORD_DRAWN_TEXT))
    zygote.notebook_client(nb, timeout=120, allow_errors=True, kernel_name="python3", store_widget_state=True,
                           resources={"metadata": {"path": str(course.NOTEBOOKS)}}).execute()
    assert not [o for o in nb.cells[0].outputs if o.output_type == "error"], "the text recorder failed"
    nb.cells.pop(0)
    return nb

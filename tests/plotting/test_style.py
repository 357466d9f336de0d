"""lecture5.plotting.style: a course figure is a picture for a student, and only text where nobody sees it.

Under nbgrader and in the hand-in's self-check run (both set ``NBGRADER_EXECUTION``) the kernel
builds every figure but never lays it out or rasterizes it. Checked in real kernels, the way a
notebook shows a figure: as the cell's last value.
"""

from __future__ import annotations

import os
import re

import nbformat
import pytest
from nbclient import NotebookClient

from lecture5 import course, notebook
from lecture5.plotting import style

CELLS = [
    "%matplotlib inline\nimport lecture5 as l5",
    "fig, ax = l5.plotting.style.new_figure(4.0, 3.0)\nax.plot([0, 1], [0, 1])\nl5.plotting.style.caption(fig, 'x')\nfig",
    "fig, ax = l5.plotting.style.new_figure(4.0, 3.0)\nax.set_title('$\\\\undefinedmacro$')\nprint('built')\nfig",
]


def _outputs(env_value):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(src) for src in CELLS])
    env = {k: v for k, v in os.environ.items() if k != "NBGRADER_EXECUTION"}
    if env_value:
        env["NBGRADER_EXECUTION"] = env_value
    NotebookClient(nb, timeout=60, kernel_name="python3", allow_errors=True).execute(env=env)
    return [cell.outputs for cell in nb.cells]


def _kinds(outputs):
    return {kind for out in outputs for kind in out.get("data", {})} | {out["output_type"] for out in outputs}


def test_a_student_sees_pictures():
    outputs = _outputs(None)
    assert "image/png" in _kinds(outputs[1]), outputs[1]
    assert "error" in _kinds(outputs[2]), "a title matplotlib cannot typeset fails when the figure is shown"


@pytest.mark.parametrize("mode", ["autograde", "validate"])
def test_unseen_runs_build_every_figure_but_draw_none(mode):
    outputs = _outputs(mode)
    assert _kinds(outputs[1]) == {"stream"}, outputs[1]
    assert outputs[1][0]["text"].strip() == style.SKIPPED
    # the same title is built without error: it is never drawn
    assert _kinds(outputs[2]) == {"stream"}, outputs[2]
    assert [line for out in outputs[2] for line in out["text"].splitlines()] == ["built", style.SKIPPED]


@pytest.mark.parametrize("mode", [None, "autograde"])
def test_pyplot_keeps_no_course_figure(monkeypatch, mode):
    """So no cell's end draws it again (pyplot's interactive mode draws every figure it keeps)."""
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if mode:
        monkeypatch.setenv("NBGRADER_EXECUTION", mode)
    else:
        monkeypatch.delenv("NBGRADER_EXECUTION", raising=False)
    before = plt.get_fignums()
    fig, axes = style.new_figure(6.0, 3.0, ncols=2, sharey=True)
    assert isinstance(fig, Figure) and len(axes) == 2 and plt.get_fignums() == before
    assert (type(fig) is Figure and isinstance(fig.canvas, FigureCanvasAgg)) is (mode is None)


#: a figure made outside new_figure would still be drawn in an unseen run
_PYPLOT_FIGURE = re.compile(r"\bplt\.(figure|subplots|subplot|gcf|axes)\(|pyplot\.(figure|subplots)\(")


def test_every_course_figure_comes_from_new_figure():
    made = [f"{p.name}: {cell.grade_id or cell.source[:40]!r}" for p in course.masters()
            for cell in notebook.cells(notebook.load(p)) if cell.cell_type == "code"
            and _PYPLOT_FIGURE.search(cell.source)]
    plotting = course.ROOT / "lecture5" / "plotting"
    made += [p.name for p in plotting.glob("*.py") if p.name != "style.py" and _PYPLOT_FIGURE.search(p.read_text())]
    assert not made, f"figures made with pyplot directly, not l5.plotting.style.new_figure: {made}"

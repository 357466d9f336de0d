"""Shared look of every figure: the Okabe–Ito colour-blind-safe palette, the figure factory (drawn once where shown, and not at all while autograding) and a caption helper."""

from __future__ import annotations

import os

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["COLORS", "BOUNDARIES", "caption", "new_figure", "grading_mode", "UnseenFigure", "SKIPPED"]

#: Okabe & Ito (2008) colours, safe for the common colour-vision deficiencies.
COLORS = {
    "blue": "#0072B2",
    "orange": "#E69F00",
    "sky": "#56B4E9",
    "green": "#009E73",
    "yellow": "#F0E442",
    "vermillion": "#D55E00",
    "purple": "#CC79A7",
    "black": "#000000",
    "grey": "#999999",
}

#: The lane world's three boundaries, each with one colour and one name wherever it is drawn
#: (chapters 6, 7 and 10): the band of demonstrated offsets, the lane edge at ±LANE_HALF_WIDTH
#: (the shoulder's push begins beyond it), and the road edge at ±CLIFF_OFFSET (off the road).
BOUNDARIES = {
    "band": dict(color=COLORS["green"], label="demonstrated band"),
    "lane_edge": dict(color=COLORS["orange"], label="lane edge (shoulder beyond)"),
    "road_edge": dict(color=COLORS["black"], label="road edge (off the road beyond)"),
}


def caption(fig, text: str) -> None:
    """Put a one-line caption under the figure saying what to notice."""
    fig.text(0.5, 0.005, text, ha="center", va="bottom", fontsize=9, style="italic", wrap=True)


def grading_mode() -> bool:
    """True while a notebook runs unseen: nbgrader sets ``NBGRADER_EXECUTION`` when it autogrades,
    and so does the hand-in's self-check run (:func:`lecture5.student.run.kernel_env`)."""
    return bool(os.environ.get("NBGRADER_EXECUTION"))


#: What an unseen run's figure shows in its cell (the graded notebook, so the feedback too).
SKIPPED = "(figure skipped while autograding)"


class UnseenFigure(Figure):
    """:func:`new_figure`'s figure while :func:`grading_mode`: a Jupyter shell shows it as one line
    of text, :data:`SKIPPED` (as a widget says it is skipped, :func:`lecture5.widgets.show`), never
    as a picture, so it is never laid out or rasterized."""

    def _ipython_display_(self):   # IPython asks this first, before any picture formatter
        print(SKIPPED)


def new_figure(width: float = 7.5, height: float = 3.0, **subplots):
    """A figure with constrained layout and room at the bottom for a caption.

    pyplot does not keep it: it is shown where it is the value of a cell, and a widget builder
    can own it; no cell's end draws it again, as pyplot's interactive mode draws every figure it
    keeps (measured: the masters ran 24% faster in a student's kernel, with the same pictures).

    While :func:`grading_mode` nobody sees a figure, and laying it out and rasterizing it were
    the largest part of a graded chapter's kernel time (chapter 6: about 2.3 s of 3). So there
    every artist of the figure is built (a figure that cannot be built still raises) and it
    shows as the line :data:`SKIPPED` (:class:`UnseenFigure`), never drawn. A figure that
    builds but cannot be drawn fails only where it is drawn: in a student's kernel, nbval of
    the notebooks, the browser tests.
    """
    if grading_mode():
        fig = UnseenFigure(figsize=(width, height), layout="constrained")
    else:
        fig = Figure(figsize=(width, height), layout="constrained")
        FigureCanvasAgg(fig)
    ax = fig.subplots(**subplots)
    fig.get_layout_engine().set(rect=(0, 0.06, 1, 0.94))
    return fig, ax

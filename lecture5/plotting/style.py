"""Shared look of every figure: the Okabe–Ito colour-blind-safe palette and a caption helper."""

from __future__ import annotations

__all__ = ["COLORS", "BOUNDARIES", "caption", "new_figure"]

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


def new_figure(width: float = 7.5, height: float = 3.0, **subplots):
    """A figure with constrained layout and room at the bottom for a caption.

    Created without showing it, so a widget builder can own it (``plt.ioff``).
    """
    import matplotlib.pyplot as plt

    with plt.ioff():
        fig, ax = plt.subplots(figsize=(width, height), layout="constrained", **subplots)
    fig.get_layout_engine().set(rect=(0, 0.06, 1, 0.94))
    return fig, ax

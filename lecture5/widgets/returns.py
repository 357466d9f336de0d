"""Simulation 1 (chapter 0): a γ slider over the hallway — go to the dock, or stay put?"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from .. import returns
from ..plotting import returns as returns_plot
from ._blit import blit_refresh
from ._common import figure_image

__all__ = ["hallway_widget"]


def _moving_artists(artists):
    """The artists that change with γ alone; the others change only with the start tile."""
    h, b, c = artists["hallway"], artists["bars"], artists["curve"]
    return [h["verdict"], b["total"], c["vline"], c["marker"]] + list(b["weighted"])


def hallway_widget(gamma: float = 0.5, start: int = 0, n_tiles: int = 6, dpi: int = 80):
    """Build the hallway simulation: sliders for γ and the start tile, the figure, a verdict line.

    Returns an ``ipywidgets.VBox`` with the attributes ``gamma_slider``,
    ``start_slider``, ``verdict`` (an ``HTML``), ``image``, ``figure``, ``artists``,
    ``output`` (errors raised in callbacks) and ``comparison`` (the current
    :class:`lecture5.returns.TripComparison`).
    """
    gammas = np.linspace(0.0, 1.0, 201)
    comparison = returns.compare_trip(gamma, start, n_tiles)
    fig, artists = returns_plot.hallway_figure(comparison, gammas,
                                               returns.go_return_curve(gammas, start, n_tiles))
    image = figure_image(fig, dpi=dpi)
    # Freeze the layout after the first render, then redraw only the artists that move.
    fig.set_layout_engine("none")
    image.refresh = blit_refresh(fig, image, _moving_artists(artists), dpi=dpi)

    gamma_slider = widgets.FloatSlider(value=gamma, min=0.0, max=1.0, step=0.01,
                                       description="discount γ", readout_format=".2f",
                                       continuous_update=True,
                                       style={"description_width": "initial"})
    start_slider = widgets.IntSlider(value=start, min=0, max=n_tiles - 2, step=1,
                                     description="start tile", continuous_update=False,
                                     style={"description_width": "initial"})
    verdict = widgets.HTML()
    output = widgets.Output()
    box = widgets.VBox([widgets.HBox([gamma_slider, start_slider]), verdict, image, output])
    box.gamma_slider, box.start_slider, box.verdict = gamma_slider, start_slider, verdict
    box.image, box.figure, box.artists, box.output = image, fig, artists, output
    box.comparison = comparison
    state = {"start": start}

    def set_verdict(c):
        colour = "#0072B2" if c.verdict == "go" else "#D55E00"
        verdict.value = f"<span style='color:{colour}'><b>{c.verdict_text}</b></span>"

    def redraw(change=None):
        with output:
            c = returns.compare_trip(gamma_slider.value, start_slider.value, n_tiles)
            curve = None
            if c.start != state["start"]:
                curve = returns.go_return_curve(gammas, c.start, n_tiles)
                state["start"] = c.start
            returns_plot.update_hallway_figure(artists, c, gammas, curve)
            box.comparison = c
            set_verdict(c)
            if curve is not None:  # the start tile moved: the still parts changed too
                image.refresh.rebackground()
            image.refresh()

    set_verdict(comparison)
    gamma_slider.observe(redraw, names="value")
    start_slider.observe(redraw, names="value")
    box.redraw = redraw
    return box

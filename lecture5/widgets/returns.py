"""Simulation 1 (chapter 0): a γ slider over the hallway — go to the dock, or stay put?"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from .. import returns
from ..plotting import returns as returns_plot
from ._common import Simulation

__all__ = ["hallway_widget"]


def _moving_artists(artists):
    """The artists γ changes (every callback), and those only the start tile changes (occasional)."""
    h, b, c = artists["hallway"], artists["bars"], artists["curve"]
    moving = [h["verdict"], b["total"], c["vline"], c["marker"], *b["weighted"]]
    occasional = [h["robot"], h["arrow"], *b["raw"], c["go_line"], c["title"]]
    return moving, occasional


def _verdict_html(comparison, decimals: int = 3) -> str:
    colour = "#0072B2" if comparison.verdict == "go" else "#D55E00"
    return f"<span style='color:{colour}'><b>{comparison.verdict_sentence(decimals)}</b></span>"


def _sliders(gamma, start, n_tiles):
    gamma_slider = widgets.FloatSlider(value=gamma, min=0.0, max=1.0, step=0.01,
                                       description="discount γ", readout_format=".2f",
                                       continuous_update=True, style={"description_width": "initial"})
    start_slider = widgets.IntSlider(value=start, min=0, max=n_tiles - 2, step=1,
                                     description="start tile", continuous_update=False,
                                     style={"description_width": "initial"})
    return gamma_slider, start_slider


def hallway_widget(gamma: float = 0.5, start: int = 0, n_tiles: int = 6, dpi: int = 80,
                   decimals: int = 3):
    """Build the hallway simulation: sliders for γ and the start tile, the figure, a verdict line.

    Every score is written with ``decimals`` decimals (chapter 0 shows 2, the slider's own
    resolution, so that the simulation does not print answers that later exercises ask for).

    Both sliders update the artists in place and redraw only those that move
    (blitted): γ moves the bars, marker and texts over a cached background; a
    new start tile also redraws the robot, the trip arrow, the reward outlines
    and the score curve into that background.

    Returns an ``ipywidgets.VBox`` (a :class:`~lecture5.widgets.Simulation`'s box)
    with the attributes ``gamma_slider``, ``start_slider``, ``verdict`` (an
    ``HTML``), ``image``, ``figure``, ``artists``, ``output`` (errors raised in
    callbacks) and ``comparison`` (the current :class:`lecture5.returns.TripComparison`).
    """
    gammas = np.linspace(0.0, 1.0, 201)
    comparison = returns.compare_trip(gamma, start, n_tiles)
    fig, artists = returns_plot.hallway_figure(comparison, gammas,
                                               returns.go_return_curve(gammas, start, n_tiles), decimals)
    moving, occasional = _moving_artists(artists)
    sim = Simulation(fig, artists, moving=moving, occasional=occasional, dpi=dpi)
    gamma_slider, start_slider = _sliders(gamma, start, n_tiles)
    sim.control(gamma_slider=gamma_slider, start_slider=start_slider)
    verdict = widgets.HTML(_verdict_html(comparison, decimals))
    shown = {"start": start}

    def redraw():
        c = returns.compare_trip(gamma_slider.value, start_slider.value, n_tiles)
        curve = None
        if c.start != shown["start"]:
            curve = returns.go_return_curve(gammas, c.start, n_tiles)
            shown["start"] = c.start
        returns_plot.update_hallway_figure(artists, c, gammas, curve, decimals)
        box.comparison = c
        verdict.value = _verdict_html(c, decimals)
        sim.refresh(rebase=curve is not None)  # a new start tile: the occasional artists moved too

    sim.on(redraw, gamma_slider, start_slider)
    box = sim.box([widgets.HBox([gamma_slider, start_slider]), verdict], verdict=verdict,
                  comparison=comparison, redraw=redraw)
    return box

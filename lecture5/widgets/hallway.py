"""Simulation 1 (chapter 0): a γ slider over the hallway — go to the dock, or stay put?"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from .. import trips
from ..plotting import hallway as hallway_plot
from ._common import figure_image

__all__ = ["hallway_widget", "blit_refresh"]


def _moving_artists(artists):
    h, b, c = artists["hallway"], artists["bars"], artists["curve"]
    return ([h["robot"], h["arrow"], h["verdict"], b["total"], c["title"], c["go_line"], c["vline"],
             c["marker"]] + list(b["raw"]) + list(b["weighted"]))


def blit_refresh(fig, image, moving, dpi: int = 80):
    """A faster ``image.refresh``: render the still parts once, then redraw only ``moving``.

    The figure is drawn once by Agg without the ``moving`` artists (they are
    marked animated) and that background is cached. Each refresh restores the
    background, draws the moving artists over it and encodes the PNG with light
    compression. The figure's layout must not change afterwards.
    """
    import io

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    fig.set_dpi(dpi)
    canvas = FigureCanvasAgg(fig)
    for artist in moving:
        artist.set_animated(True)
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)

    def refresh():
        canvas.restore_region(background)
        for artist in moving:
            fig.draw_artist(artist)
        buf = io.BytesIO()
        Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3]).save(buf, format="png", compress_level=1)
        image.value = buf.getvalue()

    refresh()
    return refresh


def hallway_widget(gamma: float = 0.5, start: int = 0, n_tiles: int = 6, dpi: int = 80):
    """Build the hallway simulation: sliders for γ and the start tile, the figure, a verdict line.

    Returns an ``ipywidgets.VBox`` with the attributes ``gamma_slider``,
    ``start_slider``, ``verdict`` (an ``HTML``), ``image``, ``figure``, ``artists``,
    ``output`` (errors raised in callbacks) and ``comparison`` (the current
    :class:`lecture5.trips.TripComparison`).
    """
    gammas = np.linspace(0.0, 1.0, 201)
    comparison = trips.compare_trip(gamma, start, n_tiles)
    fig, artists = hallway_plot.hallway_figure(comparison, gammas,
                                               trips.go_return_curve(gammas, start, n_tiles))
    image = figure_image(fig, dpi=dpi)
    # Freeze the layout after the first render, then redraw only the artists that move.
    fig.set_layout_engine("none")
    image.refresh = blit_refresh(fig, image, _moving_artists(artists), dpi=dpi)

    gamma_slider = widgets.FloatSlider(value=gamma, min=0.0, max=1.0, step=0.01,
                                       description="discount γ", readout_format=".2f",
                                       continuous_update=True,
                                       style={"description_width": "initial"})
    start_slider = widgets.IntSlider(value=start, min=0, max=n_tiles - 2, step=1,
                                     description="start tile", continuous_update=True,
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
            c = trips.compare_trip(gamma_slider.value, start_slider.value, n_tiles)
            curve = None
            if c.start != state["start"]:
                curve = trips.go_return_curve(gammas, c.start, n_tiles)
                state["start"] = c.start
            hallway_plot.update_hallway_figure(artists, c, gammas, curve)
            box.comparison = c
            set_verdict(c)
            image.refresh()

    set_verdict(comparison)
    gamma_slider.observe(redraw, names="value")
    start_slider.observe(redraw, names="value")
    box.redraw = redraw
    return box

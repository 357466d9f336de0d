"""Chapter 8's widget: the measured cliff cost with an ε slider.

The builder returns an ``ipywidgets.VBox``; its controls are attributes
(``box.epsilon_slider``, ``box.episodes_dropdown``, ``box.resample_button``) so
a test can move them without a browser, and ``box.figure``/``box.artists``
expose what is drawn. Every callback recomputes the arrays with
:func:`lecture5.compounding.cliff_curves` (the library's Monte Carlo), updates
the artists in place and re-renders the one PNG.
"""

from __future__ import annotations

import math

import numpy as np

from ..compounding import MEASURED_HORIZONS, cliff_curves
from ..plotting.compounding import cliff_cost_figure, dynamic_artists, update_cliff_cost_figure
from ._blit import blit_refresh
from ._common import figure_image

__all__ = ["cliff_cost_widget"]

EPSILON_MIN, EPSILON_MAX = 0.002, 0.3
EPISODE_CHOICES = (100, 1000, 10000)
DPI = 80


def _blit_refresh(fig, image, dynamic):
    """Give ``image`` a fast ``refresh``: re-draw only the ``dynamic`` artists over a cached background.

    The axes limits of chapter 8's figure never change, so ticks, labels,
    legend and caption are rendered once (see :func:`._blit.blit_refresh`).
    ``image.full_refresh`` keeps the ordinary full re-render, for comparison.
    """
    plain_refresh = image.refresh
    image.refresh = blit_refresh(fig, image, dynamic, dpi=DPI, freeze_layout=True)

    def full_refresh():
        for artist in dynamic:
            artist.set_animated(False)
        try:
            plain_refresh()
        finally:
            for artist in dynamic:
                artist.set_animated(True)

    image.full_refresh = full_refresh


def _status(curves, n_episodes, seed) -> str:
    cross = 1.0 / curves.epsilon
    return (f"ε = {curves.epsilon:.3f}: εH = 1 at H = 1/ε ≈ {cross:.0f} steps (purple line), "
            f"quadratic growth to its left, linear to its right. "
            f"{n_episodes} episodes per dot, seed {seed}.")


def _check_choices(epsilon, n_episodes):
    if not EPSILON_MIN <= epsilon <= EPSILON_MAX:
        raise ValueError(f"epsilon must be in [{EPSILON_MIN}, {EPSILON_MAX}]; got {epsilon!r}")
    if n_episodes not in EPISODE_CHOICES:
        raise ValueError(f"n_episodes must be one of {EPISODE_CHOICES}; got {n_episodes!r}")


def _controls(widgets, epsilon, n_episodes):
    """The ε slider (log scale), the episodes-per-dot menu and the Resample button."""
    slider = widgets.FloatLogSlider(value=epsilon, base=10, min=math.log10(EPSILON_MIN),
                                    max=math.log10(EPSILON_MAX), step=0.05,
                                    description="ε per step", readout_format=".3f",
                                    style={"description_width": "initial"},
                                    layout=widgets.Layout(width="420px"))
    dropdown = widgets.Dropdown(options=list(EPISODE_CHOICES), value=n_episodes,
                                description="episodes per dot", style={"description_width": "initial"})
    button = widgets.Button(description="Resample", icon="refresh",
                            tooltip="Draw new episodes (next seed): the dots move by about one error bar")
    return slider, dropdown, button


def cliff_cost_widget(epsilon: float = 0.02, n_episodes: int = 1000, seed: int = 0,
                      horizons=MEASURED_HORIZONS):
    """Build the cliff-cost explorer.

    Parameters
    ----------
    epsilon : starting per-step error rate (between 0.002 and 0.3)
    n_episodes : Monte Carlo episodes per measured horizon (one of 100, 1000, 10000)
    seed : seed of the measurement; the Resample button moves to the next seed
    horizons : horizons of the measured dots

    Returns
    -------
    ipywidgets.VBox with attributes ``epsilon_slider``, ``episodes_dropdown``,
    ``resample_button``, ``status``, ``image``, ``figure``, ``artists``,
    ``output``, ``curves`` (the arrays on screen) and ``seed``.
    """
    import ipywidgets as widgets

    _check_choices(epsilon, n_episodes)
    horizons = tuple(int(h) for h in horizons)

    def compute(eps, n, s):
        return cliff_curves(eps, horizons, n, rng=np.random.default_rng(s))

    curves = compute(epsilon, n_episodes, seed)
    fig, _, artists = cliff_cost_figure(curves)
    fig.set_dpi(DPI)
    image = figure_image(fig, dpi=DPI)
    _blit_refresh(fig, image, [a for panel in artists for a in dynamic_artists(panel)])

    slider, dropdown, button = _controls(widgets, epsilon, n_episodes)
    status = widgets.HTML(_status(curves, n_episodes, seed))
    output = widgets.Output()
    box = widgets.VBox([widgets.HBox([slider, dropdown, button]), image, status, output])
    box.epsilon_slider, box.episodes_dropdown, box.resample_button = slider, dropdown, button
    box.status, box.image, box.figure, box.artists, box.output = status, image, fig, artists, output
    box.curves, box.seed = curves, seed

    def redraw(*_):
        with output:
            output.outputs = ()
            try:
                box.curves = compute(slider.value, dropdown.value, box.seed)
                update_cliff_cost_figure(artists, box.curves)
                status.value = _status(box.curves, dropdown.value, box.seed)
                image.refresh()
            except Exception as exc:  # shown in the Output, not lost in the kernel log
                print(f"could not redraw: {type(exc).__name__}: {exc}")
                raise

    def resample(_):
        box.seed += 1
        redraw()

    slider.observe(redraw, names="value")
    dropdown.observe(redraw, names="value")
    button.on_click(resample)
    box.redraw = redraw
    return box

"""Chapter 8's widget: the measured cliff cost with an ε slider.

The builder returns an ``ipywidgets.VBox``; its controls are attributes
(``box.epsilon_slider``, ``box.episodes_dropdown``, ``box.resample_button``) so
a test can move them without a browser, and ``box.figure``/``box.artists``
expose what is drawn. Every callback recomputes the arrays with
:func:`lecture5.compounding.cliff_curves` (the library's Monte Carlo), updates
the artists in place and redraws only what moved (blitted) into the one PNG.
"""

from __future__ import annotations

import math

import ipywidgets as widgets
import numpy as np

from ..compounding import MEASURED_HORIZONS, cliff_curves
from ..plotting.compounding import cliff_cost_figure, dynamic_artists, update_cliff_cost_figure
from ._common import Simulation

__all__ = ["cliff_cost_widget"]

EPSILON_MIN, EPSILON_MAX = 0.002, 0.3
EPISODE_CHOICES = (100, 1000, 10000)
DPI = 80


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


def _controls(epsilon, n_episodes):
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

    Every control re-measures the curves and redraws only the artists that move
    (curves, dots, error bars, the εH = 1 line) over the cached axes (blitted).

    Parameters
    ----------
    epsilon : starting per-step error rate (between 0.002 and 0.3)
    n_episodes : Monte Carlo episodes per measured horizon (one of 100, 1000, 10000)
    seed : seed of the measurement; the Resample button moves to the next seed
    horizons : horizons of the measured dots

    Returns
    -------
    ipywidgets.VBox, a :class:`~lecture5.widgets.Simulation`'s box, with attributes
    ``epsilon_slider``, ``episodes_dropdown``, ``resample_button``, ``status``,
    ``image`` (``image.full_refresh()`` renders without blitting, for comparison),
    ``figure``, ``artists``, ``output``, ``curves`` (the arrays on screen) and ``seed``.
    """
    _check_choices(epsilon, n_episodes)
    horizons = tuple(int(h) for h in horizons)

    def compute(eps, n, s):
        return cliff_curves(eps, horizons, n, rng=np.random.default_rng(s))

    curves = compute(epsilon, n_episodes, seed)
    fig, _, artists = cliff_cost_figure(curves)
    sim = Simulation(fig, artists, moving=[a for panel in artists for a in dynamic_artists(panel)], dpi=DPI)
    slider, dropdown, button = _controls(epsilon, n_episodes)
    sim.control(epsilon_slider=slider, episodes_dropdown=dropdown, resample_button=button)
    status = widgets.HTML(_status(curves, n_episodes, seed))

    def redraw():
        box.curves = compute(slider.value, dropdown.value, box.seed)
        update_cliff_cost_figure(artists, box.curves)
        status.value = _status(box.curves, dropdown.value, box.seed)
        sim.refresh()

    def resample():
        box.seed += 1
        redraw()

    sim.on(redraw, slider, dropdown)
    sim.on(resample, button)
    box = sim.box([widgets.HBox([slider, dropdown, button])], [status], status=status, curves=curves,
                  seed=seed, redraw=redraw)
    return box

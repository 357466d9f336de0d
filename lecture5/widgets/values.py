"""Simulation 3 (chapter 4): the hallway's values under "always toward the dock", with a γ slider."""

from __future__ import annotations

import ipywidgets as widgets

from ..evaluation import evaluate_exact, q_values
from ..mdp import hallway, toward_dock
from ..value_sims import lean_toward_dock
from ..plotting import style
from ..plotting.values import draw_q_grid, draw_value_tiles, update_q_grid, update_value_tiles
from ._common import figure_image
from ._blit import blit_refresh

__all__ = ["value_heatmap_widget"]


def value_heatmap_widget(n_tiles: int = 6, gamma: float = 0.9, policy=None):
    """A γ slider and a policy menu over a heat strip of V^π(s) and a grid of Q^π(s, a) for the hallway.

    The figure is drawn once; each change re-solves V^π exactly
    (:func:`lecture5.evaluate_exact`), derives Q^π (:func:`lecture5.q_values`)
    and updates the image data and the printed numbers in place. The menu
    offers "always toward the dock" (the default) and the stochastic
    "right 80% / left 20%"; pass ``policy`` to show only that one.

    Returns
    -------
    ipywidgets.VBox
        With attributes ``gamma_slider``, ``policy_menu``, ``image``
        (``image.refresh()`` re-renders), ``figure``, ``artists``
        (``{"V": ..., "Q": ...}``), ``mdp``, ``policy`` (the one shown) and
        ``output`` (errors raised in the callbacks).
    """
    mdp = hallway(n_tiles=n_tiles)
    if policy is None:
        policies = {"always toward the dock": toward_dock(mdp),
                    "right 80% / left 20%": lean_toward_dock(mdp, 0.8)}
    else:
        policies = {"the given policy": policy}
    policy = next(iter(policies.values()))
    fig, (ax_v, ax_q) = style.new_figure(7.5, 4.4, nrows=2, height_ratios=(1, 2.2))
    V = evaluate_exact(mdp, policy, gamma)
    artists = {"V": draw_value_tiles(ax_v, V, mdp.state_names),
               "Q": draw_q_grid(ax_q, q_values(mdp, V, gamma), mdp.state_names, mdp.action_names)}
    fig.colorbar(artists["V"]["image"], ax=(ax_v, ax_q), label="value (reward units)", shrink=0.9)
    style.caption(fig, "Far tiles are worth little when γ is small; a patient robot (γ near 1) "
                       "values every tile.")
    image = figure_image(fig)
    # Freeze the layout after the first render; later refreshes redraw only the images and numbers.
    fig.set_layout_engine("none")
    moving = [artists[k]["image"] for k in ("V", "Q")] + [
        t for k in ("V", "Q") for t in artists[k]["texts"].ravel()]
    image.refresh = blit_refresh(fig, image, moving, dpi=90)
    slider = widgets.FloatSlider(value=gamma, min=0.0, max=1.0, step=0.01, description="discount γ",
                                 readout=True, readout_format=".2f", continuous_update=True,
                                 style={"description_width": "initial"},
                                 layout=widgets.Layout(width="420px"))
    menu = widgets.Dropdown(options=list(policies), description="policy π",
                            style={"description_width": "initial"}, layout=widgets.Layout(width="300px"))
    output = widgets.Output()

    def redraw():
        with output:
            g = float(slider.value)
            box.policy = policies[menu.value]
            V_new = evaluate_exact(mdp, box.policy, g)
            update_value_tiles(artists["V"], V_new)
            update_q_grid(artists["Q"], q_values(mdp, V_new, g))
            image.refresh()

    slider.observe(lambda change: redraw(), names="value")
    menu.observe(lambda change: redraw(), names="value")
    box = widgets.VBox([widgets.HBox([slider, menu]), image, output])
    box.gamma_slider, box.policy_menu, box.image, box.figure, box.artists = slider, menu, image, fig, artists
    box.mdp, box.policy, box.output = mdp, policy, output
    return box

"""Simulations 3 and 4: the hallway's values with a γ slider (chapter 4), and the Bellman backup
stepper, one sweep per click (chapter 5).
"""

from __future__ import annotations

import ipywidgets as widgets

from ..evaluation import BackupStepper, evaluate_exact, q_values
from ..mdp import hallway, lean_toward_dock, toward_dock
from ..plotting import style
from ..plotting.evaluation import (draw_backup_bars, draw_q_grid, draw_value_tiles, update_backup_bars,
                                   update_q_grid, update_value_tiles)
from ._common import Simulation

__all__ = ["value_heatmap_widget", "backup_stepper_widget"]


def _policies(mdp, policy=None) -> dict:
    """The policy menu's entries: "always toward the dock" and "right 80% / left 20%", or just ``policy``."""
    if policy is not None:
        return {"the given policy": policy}
    return {"always toward the dock": toward_dock(mdp), "right 80% / left 20%": lean_toward_dock(mdp, 0.8)}


def _policy_menu(policies: dict, width: str):
    return widgets.Dropdown(options=list(policies), description="policy π",
                            style={"description_width": "initial"}, layout=widgets.Layout(width=width))


def _heatmap_figure(mdp, policy, gamma):
    """The V strip over the Q grid with one colour bar, drawn once; returns ``(fig, artists, moving)``."""
    fig, (ax_v, ax_q) = style.new_figure(7.5, 4.4, nrows=2, height_ratios=(1, 2.2))
    V = evaluate_exact(mdp, policy, gamma)
    artists = {"V": draw_value_tiles(ax_v, V, mdp.state_names),
               "Q": draw_q_grid(ax_q, q_values(mdp, V, gamma), mdp.state_names, mdp.action_names)}
    fig.colorbar(artists["V"]["image"], ax=(ax_v, ax_q), label="value (reward units)", shrink=0.9)
    style.caption(fig, "Far tiles are worth little when γ is small; a patient robot (γ near 1) "
                       "values every tile.")
    moving = [artists[k]["image"] for k in ("V", "Q")] + [
        t for k in ("V", "Q") for t in artists[k]["texts"].ravel()]
    return fig, artists, moving


def value_heatmap_widget(n_tiles: int = 6, gamma: float = 0.9, policy=None):
    """A γ slider and a policy menu over a heat strip of V^π(s) and a grid of Q^π(s, a) for the hallway.

    The figure is drawn once; each change re-solves V^π exactly
    (:func:`lecture5.evaluate_exact`), derives Q^π (:func:`lecture5.q_values`)
    and updates the image data and the printed numbers in place (blitted).
    The menu offers "always toward the dock" (the default) and the stochastic
    "right 80% / left 20%"; pass ``policy`` to show only that one.

    Returns
    -------
    ipywidgets.VBox
        A :class:`~lecture5.widgets.Simulation`'s box, with attributes
        ``gamma_slider``, ``policy_menu``, ``image`` (``image.refresh()``
        re-renders), ``figure``, ``artists`` (``{"V": ..., "Q": ...}``), ``mdp``,
        ``policy`` (the one shown) and ``output`` (errors raised in the callbacks).
    """
    mdp = hallway(n_tiles=n_tiles)
    policies = _policies(mdp, policy)
    policy = next(iter(policies.values()))
    fig, artists, moving = _heatmap_figure(mdp, policy, gamma)
    sim = Simulation(fig, artists, moving=moving)
    slider = widgets.FloatSlider(value=gamma, min=0.0, max=1.0, step=0.01, description="discount γ",
                                 readout=True, readout_format=".2f", continuous_update=True,
                                 style={"description_width": "initial"}, layout=widgets.Layout(width="420px"))
    menu = _policy_menu(policies, "300px")
    sim.control(gamma_slider=slider, policy_menu=menu)

    def redraw():
        g = float(slider.value)
        box.policy = policies[menu.value]
        V_new = evaluate_exact(mdp, box.policy, g)
        update_value_tiles(artists["V"], V_new)
        update_q_grid(artists["Q"], q_values(mdp, V_new, g))
        sim.refresh()

    sim.on(redraw, slider, menu)
    box = sim.box([widgets.HBox([slider, menu])], mdp=mdp, policy=policy)
    return box


def _stepper_figure(stepper, names):
    """The stepper's bars, drawn once; returns ``(fig, artists, moving)`` (what each sweep redraws)."""
    fig, ax = style.new_figure(7.5, 3.4)
    artists = draw_backup_bars(ax, stepper.V, names, stepper.exact)
    style.caption(fig, "Each sweep the dock's +1 reaches one more tile to the left; "
                       "the bars then rest on their fixed point.")
    moving = list(artists["bars"]) + [artists["targets"]] + list(artists["labels"]) + [artists["counter"]]
    return fig, artists, moving


def _stepper_buttons():
    backup = widgets.Button(description="Backup (1 sweep)", button_style="primary", icon="step-forward",
                            layout=widgets.Layout(width="auto"),
                            tooltip="Apply one Bellman backup to every tile at once: "
                                    "V(s) ← r + γ·V(next tile)")
    reset = widgets.Button(description="Reset", icon="undo", tooltip="Set every value back to 0",
                           layout=widgets.Layout(width="auto"))
    return backup, reset


def _status(stepper) -> str:
    return f"sweep {stepper.sweeps} · largest distance to the fixed point {stepper.max_error:.3g}"


def backup_stepper_widget(n_tiles: int = 10, gamma: float = 0.9, policy=None):
    """Backup and Reset buttons over bars of V_k(s) for a hallway, starting from V_0 = 0.

    Each click on Backup applies one synchronous sweep V ← r_π + γ P_π V
    (:class:`lecture5.evaluation.BackupStepper`) and updates the bar heights,
    labels, colours and the sweep counter in place (blitted). Under "always
    toward the dock" the dock's reward reaches one more tile per sweep. A
    policy menu switches to the stochastic "right 80% / left 20%" (and starts
    over from zeros); pass ``policy`` to offer only that one.

    Returns
    -------
    ipywidgets.VBox
        A :class:`~lecture5.widgets.Simulation`'s box, with attributes
        ``backup_button``, ``reset_button``, ``policy_menu``, ``status`` (a Label
        repeating the sweep counter), ``image``, ``figure``, ``artists``,
        ``stepper`` (the current :class:`~lecture5.evaluation.BackupStepper`) and ``output``.
    """
    mdp = hallway(n_tiles=n_tiles)
    policies = _policies(mdp, policy)
    stepper = BackupStepper(mdp, next(iter(policies.values())), gamma)
    fig, artists, moving = _stepper_figure(stepper, mdp.state_names)
    sim = Simulation(fig, artists, moving=moving)
    backup, reset = _stepper_buttons()
    menu = _policy_menu(policies, "280px")
    sim.control(backup_button=backup, reset_button=reset, policy_menu=menu)
    status = widgets.Label(_status(stepper))

    def redraw():
        update_backup_bars(artists, box.stepper.V, box.stepper.sweeps, box.stepper.change)
        status.value = _status(box.stepper)
        sim.refresh()

    def new_policy():
        box.stepper = BackupStepper(mdp, policies[menu.value], gamma)
        artists["exact"] = box.stepper.exact
        artists["targets"].set_ydata(box.stepper.exact)
        redraw()

    def sweep():
        box.stepper.step()
        redraw()

    def start_over():
        box.stepper.reset()
        redraw()

    sim.on(sweep, backup)
    sim.on(start_over, reset)
    sim.on(new_policy, menu)
    box = sim.box([widgets.HBox([backup, reset, menu, status])], status=status, stepper=stepper)
    return box

"""Simulation 4 (chapter 5): the Bellman backup stepper, one sweep per click."""

from __future__ import annotations

import ipywidgets as widgets

from ..mdp import hallway, toward_dock
from ..plotting import style
from ..plotting.bellman import draw_backup_bars, update_backup_bars
from ..value_sims import BackupStepper, lean_toward_dock
from ._common import figure_image
from ._blit import blit_refresh

__all__ = ["backup_stepper_widget"]


def backup_stepper_widget(n_tiles: int = 10, gamma: float = 0.9, policy=None):
    """Backup and Reset buttons over bars of V_k(s) for a hallway, starting from V_0 = 0.

    Each click on Backup applies one synchronous sweep V ← r_π + γ P_π V
    (:class:`lecture5.value_sims.BackupStepper`) and updates the bar heights,
    labels, colours and the sweep counter in place. Under "always toward the
    dock" the dock's reward reaches one more tile per sweep. A policy menu
    switches to the stochastic "right 80% / left 20%" (and starts over from
    zeros); pass ``policy`` to offer only that one.

    Returns
    -------
    ipywidgets.VBox
        With attributes ``backup_button``, ``reset_button``, ``policy_menu``,
        ``status`` (a Label repeating the sweep counter), ``image``,
        ``figure``, ``artists``, ``stepper`` (the current
        :class:`~lecture5.value_sims.BackupStepper`) and ``output``.
    """
    mdp = hallway(n_tiles=n_tiles)
    if policy is None:
        policies = {"always toward the dock": toward_dock(mdp),
                    "right 80% / left 20%": lean_toward_dock(mdp, 0.8)}
    else:
        policies = {"the given policy": policy}
    stepper = BackupStepper(mdp, next(iter(policies.values())), gamma)
    fig, ax = style.new_figure(7.5, 3.4)
    artists = draw_backup_bars(ax, stepper.V, mdp.state_names, stepper.exact)
    style.caption(fig, "Each sweep the dock's +1 reaches one more tile to the left; "
                       "the bars then rest on their fixed point.")
    image = figure_image(fig)
    # Freeze the layout after the first render; later refreshes redraw only bars, labels and counter.
    fig.set_layout_engine("none")
    moving = list(artists["bars"]) + [artists["targets"]] + list(artists["labels"]) + [artists["counter"]]
    image.refresh = blit_refresh(fig, image, moving, dpi=90)
    backup = widgets.Button(description="Backup (1 sweep)", button_style="primary", icon="step-forward",
                            layout=widgets.Layout(width="auto"),
                            tooltip="Apply one Bellman backup to every tile at once: "
                                    "V(s) ← r + γ·V(next tile)")
    reset = widgets.Button(description="Reset", icon="undo", tooltip="Set every value back to 0",
                           layout=widgets.Layout(width="auto"))
    menu = widgets.Dropdown(options=list(policies), description="policy π",
                            style={"description_width": "initial"}, layout=widgets.Layout(width="280px"))
    status = widgets.Label()
    output = widgets.Output()

    def redraw():
        st = box.stepper
        update_backup_bars(artists, st.V, st.sweeps, st.change)
        status.value = f"sweep {st.sweeps} · largest distance to the fixed point {st.max_error:.3g}"
        image.refresh()

    def on_backup(_):
        with output:
            box.stepper.step()
            redraw()

    def on_reset(_):
        with output:
            box.stepper.reset()
            redraw()

    def on_policy(change):
        with output:
            box.stepper = BackupStepper(mdp, policies[change["new"]], gamma)
            artists["exact"] = box.stepper.exact
            artists["targets"].set_ydata(box.stepper.exact)
            redraw()

    backup.on_click(on_backup)
    reset.on_click(on_reset)
    menu.observe(on_policy, names="value")
    status.value = f"sweep 0 · largest distance to the fixed point {stepper.max_error:.3g}"
    box = widgets.VBox([widgets.HBox([backup, reset, menu, status]), image, output])
    box.backup_button, box.reset_button, box.policy_menu, box.status = backup, reset, menu, status
    box.image, box.figure, box.artists, box.stepper, box.output = image, fig, artists, stepper, output
    return box

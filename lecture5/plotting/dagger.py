"""Drawing for chapter 9 (DAgger): the DAgger clone's path next to BC's, and each learner's cost against H.

``draw_dagger_road`` is Simulation 5's road (:func:`lecture5.plotting.cliffwalk.draw_cliff_walk`)
with one more path, the DAgger clone's; ``update_dagger_road`` moves the paths in place.
``draw_cost_curves`` draws one cost of a :class:`lecture5.dagger.LearnerCosts` against
the horizon on log–log axes, next to chapter 8's guides ε·H and ε·H² (and the ceiling H);
``update_cost_curves`` changes it in place, so a slider never rebuilds the figure.
``dagger_cost_figure`` puts both costs side by side for the notebook.
"""

from __future__ import annotations

import numpy as np

from ..compounding import bc_bound, naive_cost
from ..dagger import learner_label
from .cliffwalk import PATH_STYLES, draw_cliff_walk, update_cliff_walk
from .style import COLORS, caption, new_figure

__all__ = ["LEARNER_STYLES", "draw_dagger_road", "update_dagger_road", "draw_cost_curves",
           "update_cost_curves", "cost_artists", "dagger_cost_figure", "CAPTION", "H_LIMITS", "COST_LIMITS",
           "ROAD_STYLES"]

#: Colour, line style and marker of each learner's curve (DAgger rounds share the DAgger style).
LEARNER_STYLES = {
    "clone": dict(color=COLORS["vermillion"], ls="-", marker="o"),
    "recovery": dict(color=COLORS["blue"], ls="-", marker="s"),
    "dagger": dict(color=COLORS["purple"], ls="-", marker="D"),
    "expert": dict(color=COLORS["grey"], ls="--", marker="^"),
}
#: The DAgger clone's path on the road.
DAGGER_PATH = dict(color=COLORS["purple"], ls="-", label="DAgger clone")
#: What to notice in :func:`dagger_cost_figure`.
CAPTION = ("Same kicks for all. Clean BC climbs like ε·H² to the ceiling; the expert runs parallel to ε·H; "
           "DAgger starts lowest, then bends up.")
#: Fixed axis ranges of the cost panel (steps): moving a slider moves the curves, never the axes.
H_LIMITS = (18, 1100)
COST_LIMITS = {"outside": (0.05, 1200.0), "off_road": (0.0, 1.02)}
_YLABELS = {"outside": "steps outside the demonstrated band", "off_road": "chance of leaving the road"}
_GUIDES = {
    "naive": dict(color=COLORS["green"], lw=1.3, ls="-.", label="ε·H (chapter 8's naive count)"),
    "bound": dict(color=COLORS["black"], lw=1.1, ls="--", label="ε·H² (chapter 8's bound)"),
    "ceiling": dict(color=COLORS["grey"], lw=1.0, ls=":", label="ceiling: every step, H"),
}


def _style(name: str, shade: float = 1.0) -> dict:
    """A learner's style; ``shade`` in (0, 1] lightens a DAgger round's colour (earlier rounds lighter)."""
    st = dict(LEARNER_STYLES["dagger" if name.startswith("dagger") else name])
    if shade < 1.0:
        st["alpha"] = shade
    return st


def draw_dagger_road(ax, band, road_length: float) -> dict:
    """Simulation 5's road with the clean clone's, the DAgger clone's and the expert's paths.

    Returns the artists of :func:`~lecture5.plotting.cliffwalk.draw_cliff_walk`, whose
    ``paths`` and ``dots`` gain a ``"dagger"`` entry; the legend sits under the axes.
    """
    artists = draw_cliff_walk(ax, band, road_length, policies=("clone", "expert"))
    line, = ax.plot([], [], color=DAGGER_PATH["color"], ls=DAGGER_PATH["ls"], lw=2, label=DAGGER_PATH["label"])
    dot, = ax.plot([], [], "o", color=DAGGER_PATH["color"], ms=8, mec=COLORS["black"], mew=0.8, clip_on=False)
    dot.set_in_layout(False)
    artists["paths"] = {"clone": artists["paths"]["clone"], "dagger": line, "expert": artists["paths"]["expert"]}
    artists["dots"] = {"clone": artists["dots"]["clone"], "dagger": dot, "expert": artists["dots"]["expert"]}
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3, fontsize=8, frameon=False,
              handlelength=1.6)
    return artists


def update_dagger_road(artists, episodes: dict, title: str = "") -> dict:
    """Show each policy's whole episode (``{"clone": Episode, "dagger": Episode, "expert": Episode or None}``)."""
    return update_cliff_walk(artists, episodes, title=title)


def _errorbars(ax, name, shade=1.0):
    st = _style(name, shade)
    return ax.errorbar([], [], yerr=[], ms=4.5, lw=1.6, capsize=2.5, elinewidth=1.0, label=learner_label(name),
                       **st)


def _shades(names) -> dict:
    """Several DAgger rounds on one panel: the last one in full colour, earlier ones lighter."""
    rounds = [n for n in names if n.startswith("dagger")]
    return {n: 0.35 + 0.65 * (i + 1) / len(rounds) for i, n in enumerate(rounds)}


def _set_errorbars(container, x, y, err) -> None:
    """Move an ErrorbarContainer in place: its line and markers, bars and caps."""
    data_line, caplines, barcols = container.lines
    data_line.set_data(x, y)
    if barcols:
        barcols[0].set_segments([np.array([[xi, a], [xi, b]]) for xi, a, b in zip(x, y - err, y + err)])
    for cap, ends in zip(caplines, (y - err, y + err)):
        cap.set_data(x, ends)


def draw_cost_curves(ax, costs, names=None, cost: str = "outside", legend: str | None = "upper left",
                     labels: dict | None = None, slots: dict | None = None) -> dict:
    """One cost of each learner against the horizon (mean ± 1 standard error), with chapter 8's guides.

    Parameters
    ----------
    costs : :class:`lecture5.dagger.LearnerCosts`
    names : learners to draw (default: all of ``costs.names``); each is a curve slot
        that :func:`update_cost_curves` can later fill with another learner of the same style
    cost : ``"outside"`` (steps outside the band, log–log, with ε·H, ε·H² and the ceiling H)
        or ``"off_road"`` (chance of leaving the road, log x)
    legend : where to put the legend (a matplotlib ``loc``; ``"below"`` puts it under the
        axes, out of the curves' way), or None for none
    labels : legend text of some slots, instead of the learner's name (a widget whose
        ``"dagger"`` slot shows the round a slider picks calls it "DAgger clone")
    slots : the learner a slot shows, where it differs from the slot's name
        (``{"dagger": "dagger 3"}``); a slot is styled by its own name

    Returns
    -------
    dict with ``"curves"`` (ErrorbarContainer by slot name), ``"guides"`` (Line2D by name,
    empty for ``"off_road"``), ``"cost"`` and ``"ax"``.
    """
    names = tuple(costs.names if names is None else names)
    art = {"ax": ax, "cost": cost, "curves": {}, "guides": {}, "slots": {**dict(zip(names, names)), **(slots or {})}}
    grid = np.geomspace(*H_LIMITS, 60)
    if cost == "outside":
        for g in ("ceiling", "naive", "bound"):
            art["guides"][g], = ax.plot(grid, grid if g == "ceiling" else np.full(grid.shape, np.nan), **_GUIDES[g])
        ax.set_yscale("log")
    shades = _shades(names)
    for name in names:
        art["curves"][name] = _errorbars(ax, name, shades.get(name, 1.0))
        if labels and name in labels:
            art["curves"][name].set_label(labels[name])
    ax.set_xscale("log")
    ax.set_xlim(*H_LIMITS)
    ax.set_ylim(*COST_LIMITS[cost])
    ax.minorticks_off()
    ax.set_xticks([25, 50, 100, 200, 400, 800], labels=["25", "50", "100", "200", "400", "800"])
    ax.set_xlabel("horizon H (steps; 1 step = 1 m of road)")
    ax.set_ylabel(_YLABELS[cost])
    ax.grid(True, alpha=0.3)
    if legend == "below":
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, fontsize=7.5, frameon=False)
    elif legend:
        ax.legend(loc=legend, fontsize=7.5, frameon=True, framealpha=0.9)
    update_cost_curves(art, costs)
    return art


def update_cost_curves(artists: dict, costs, slots: dict | None = None) -> None:
    """Show ``costs`` in place: each slot's curve, and the guides for its ε.

    ``slots`` maps a curve slot to the learner it now shows (``{"dagger": "dagger 3"}``);
    slots not named keep their learner. The legend is not redrawn: label such a slot
    for what it stands for (``labels=`` of :func:`draw_cost_curves`).
    """
    if slots:
        artists["slots"].update(slots)
    x = costs.horizons.astype(float)
    for slot, container in artists["curves"].items():
        name = artists["slots"][slot]
        _set_errorbars(container, x, costs.mean(name, artists["cost"]), costs.sem(name, artists["cost"]))
    grid = artists["guides"].get("ceiling")
    if grid is not None:
        h = np.asarray(grid.get_xdata(), dtype=float)
        artists["guides"]["naive"].set_ydata(naive_cost(costs.epsilon, h.round()))
        artists["guides"]["bound"].set_ydata(bc_bound(costs.epsilon, h.round()))


def cost_artists(artists: dict) -> list:
    """The artists an update moves (for blitting): every curve's line, caps and bars, and the ε guides."""
    out = []
    for container in artists["curves"].values():
        data_line, caplines, barcols = container.lines
        out += [data_line, *caplines, *barcols]
    return out + [artists["guides"][g] for g in ("naive", "bound") if g in artists["guides"]]


def dagger_cost_figure(costs, names=None, text: str | None = None, width: float = 10.5, height: float = 4.2):
    """Both costs against H, side by side: steps outside the band (log–log) and the chance of leaving the road.

    Returns ``(fig, axes, artists)`` with one artist dict per panel.
    """
    fig, axes = new_figure(width, height, ncols=2)
    artists = [draw_cost_curves(axes[0], costs, names, "outside", legend=None),
               draw_cost_curves(axes[1], costs, names, "off_road", legend=None)]
    handles, labels = axes[0].get_legend_handles_labels()
    axes[1].legend(handles, labels, loc="upper left", fontsize=7.5, frameon=True, framealpha=0.9)
    axes[0].set_title(f"steps off the demonstrated states, ε = {costs.epsilon:g}", fontsize=10)
    axes[1].set_title("how often the car leaves the road", fontsize=10)
    caption(fig, text or CAPTION)
    return fig, axes, artists


#: Re-exported so a builder needs one import for the road's styles.
ROAD_STYLES = {**{k: PATH_STYLES[k] for k in ("clone", "expert")}, "dagger": DAGGER_PATH}

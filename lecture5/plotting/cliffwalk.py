"""Drawing for Simulation 5, the cliff walk (chapter 7): the road from above, the band, the paths.

``draw_cliff_walk`` draws the static road once and returns the artists;
``update_cliff_walk`` moves the paths and dots in place, so a widget never
rebuilds the figure.
"""

from __future__ import annotations

import numpy as np

from ..lane import CLIFF_OFFSET, LANE_HALF_WIDTH
from .style import BOUNDARIES, COLORS

__all__ = ["PATH_STYLES", "draw_cliff_walk", "update_cliff_walk", "draw_recovery_comparison"]

#: Colour, line style and legend label of each policy's path.
PATH_STYLES = {
    "clone": dict(color=COLORS["vermillion"], ls="-", label="clone (clean demos)"),
    "recovery": dict(color=COLORS["blue"], ls="-", label="clone (demos with recoveries)"),
    "expert": dict(color=COLORS["grey"], ls="--", label="expert, same kicks"),
}
_YMAX = CLIFF_OFFSET + 0.6


def draw_cliff_walk(ax, band, road_length: float, policies=tuple(PATH_STYLES)):
    """The road seen from above: the demonstrated band, the road edges, the drop beyond them.

    Parameters
    ----------
    band : (low, high), in m
    road_length : float, in m (the x-axis runs from 0 to it)
    policies : names of PATH_STYLES to make a path and a dot for (and a legend entry)

    Returns
    -------
    dict with ``band``, ``paths`` and ``dots`` (dicts of Line2D by policy name),
    ``kicks`` (Line2D of the kick markers) and ``title`` (Text).
    """
    low, high = band
    ax.set_xlim(0.0, road_length)
    ax.set_ylim(-_YMAX, _YMAX)
    for sign in (-1.0, 1.0):
        edge = sign * CLIFF_OFFSET
        ax.fill_between([0.0, road_length], edge, sign * _YMAX, color=COLORS["grey"], alpha=0.35, lw=0,
                        hatch="//", edgecolor=COLORS["black"])
        ax.axhline(edge, color=BOUNDARIES["road_edge"]["color"], lw=1.2,
                   label=BOUNDARIES["road_edge"]["label"] if sign > 0 else None)
        ax.text(0.01 * road_length, sign * (CLIFF_OFFSET + 0.3), "off the road", fontsize=8, va="center",
                bbox=dict(facecolor="white", edgecolor="none", pad=1.0))
    band_artist = ax.axhspan(low, high, color=BOUNDARIES["band"]["color"], alpha=0.25, lw=0,
                             label=BOUNDARIES["band"]["label"])
    for sign in (-1.0, 1.0):
        ax.axhline(sign * LANE_HALF_WIDTH, color=BOUNDARIES["lane_edge"]["color"], lw=1.3, ls="--",
                   label=BOUNDARIES["lane_edge"]["label"] if sign > 0 else None)
    ax.axhline(0.0, color=COLORS["grey"], lw=0.6, ls=":")
    paths, dots = {}, {}
    for name in policies:
        st = PATH_STYLES[name]
        paths[name], = ax.plot([], [], color=st["color"], ls=st["ls"], lw=2 if name != "expert" else 1.3,
                               label=st["label"])
        dots[name], = ax.plot([], [], "o", color=st["color"], ms=8, mec=COLORS["black"], mew=0.8, clip_on=False)
        dots[name].set_in_layout(False)  # an unclipped empty marker would confuse constrained layout
    kicks, = ax.plot([], [], ls="", marker="|", ms=7, color=COLORS["black"], label="steering kick (ε)")
    ax.set_xlabel("distance along the road (m)")
    ax.set_ylabel("lateral offset (m)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.02), fontsize=8, frameon=False, handlelength=1.6,
              borderaxespad=0.0)
    title = ax.set_title("seed 0 · ε = 0.00 · step 0", fontsize=10, loc="left")  # reserves room in the layout
    return {"band": band_artist, "paths": paths, "dots": dots, "kicks": kicks, "title": title}


def update_cliff_walk(artists, episodes: dict, upto: int | None = None, title: str = ""):
    """Show each episode's path up to step ``upto`` with its dot there; hide the others.

    Parameters
    ----------
    episodes : dict mapping a policy name of PATH_STYLES to an Episode, or to None (hidden)
    upto : int, optional
        Last step to show (default: the whole episode).
    """
    kick_x = np.array([])
    for name in artists["paths"]:
        ep = episodes.get(name)
        line, dot = artists["paths"][name], artists["dots"][name]
        if ep is None:
            line.set_data([], [])
            dot.set_data([], [])
            continue
        n = ep.offsets.size if upto is None else int(min(max(upto, 0), ep.offsets.size - 1)) + 1
        x, y = ep.distance[:n], np.clip(ep.offsets[:n], -_YMAX, _YMAX)
        line.set_data(x, y)
        dot.set_data(x[-1:], y[-1:])
        if name in ("clone", "recovery") and kick_x.size == 0:
            kick_steps = np.flatnonzero(ep.kicks[: n - 1])
            kick_x = ep.distance[kick_steps]
    artists["kicks"].set_data(kick_x, np.full(kick_x.size, -_YMAX + 0.15))
    artists["title"].set_text(title)
    return artists


def draw_recovery_comparison(ax, comparison):
    """Mean steps in the band against ε, with ±1 standard-error bars, for each policy.

    ``comparison`` is a :class:`lecture5.cliffwalk.RecoveryComparison`.
    Returns a dict of the errorbar containers by policy name.
    """
    out = {}
    eps = comparison.epsilons
    for i, name in enumerate(("clone", "recovery", "expert")):
        st = PATH_STYLES[name]
        out[name] = ax.errorbar(eps, comparison.mean[name], yerr=comparison.sem[name], color=st["color"],
                                ls=st["ls"], marker="os^"[i], ms=5, capsize=3, label=st["label"])
    ax.axhline(comparison.horizon, color=COLORS["black"], lw=0.8, ls=":", label=f"all {comparison.horizon} steps")
    ax.set_ylim(0, comparison.horizon * 1.08)
    ax.set_xlabel("per-step error ε (probability of a kick)")
    ax.set_ylabel("mean steps in the band")
    ax.legend(loc="lower left", fontsize=8, frameon=False)
    return out

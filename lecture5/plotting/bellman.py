"""Drawing for chapter 5: the values of the backup stepper as labelled bars."""

from __future__ import annotations

import numpy as np
from matplotlib.patches import Patch

from .style import COLORS

__all__ = ["draw_backup_bars", "update_backup_bars"]

_MOVING, _SETTLED = COLORS["sky"], COLORS["blue"]


def draw_backup_bars(ax, V, names, exact, ylim=(-0.75, 1.25)):
    """Bars of V_k(s), one per tile, with the value printed on each bar and the fixed point V^π as ticks.

    A bar turns dark once it sits on its fixed point. Returns a dict of
    artists for :func:`update_backup_bars`: ``bars``, ``labels`` (Text per
    bar), ``targets`` (the fixed-point markers), ``counter`` (the sweep-counter
    Text) and ``exact`` (the fixed point itself).
    """
    V = np.asarray(V, dtype=float)
    exact = np.asarray(exact, dtype=float)
    x = np.arange(V.size)
    bars = ax.bar(x, V, width=0.7, color=_MOVING, edgecolor="black", lw=0.5)
    labels = [ax.text(i, 0.0, "", ha="center", fontsize=8) for i in x]
    (targets,) = ax.plot(x, exact, ls="none", marker="_", markersize=20, mew=2.5,
                         color=COLORS["vermillion"], label="fixed point V$^π$(s)")
    ax.axhline(0, color="black", lw=0.6)
    counter = ax.text(0.01, 0.97, "", transform=ax.transAxes, ha="left", va="top", fontsize=10,
                      bbox=dict(boxstyle="round", fc="white", ec=COLORS["grey"]))
    ax.set_xticks(x, [n.replace("tile ", "") for n in names])
    ax.set_xlabel("tile (dock on the right)")
    ax.set_ylabel("V$_k$(s) after k sweeps\n(reward units)")
    ax.set_ylim(*ylim)
    ax.grid(axis="y", alpha=0.3)
    handles = [Patch(color=_MOVING, label="not there yet"),
               Patch(color=_SETTLED, label="on its fixed point"), targets]
    ax.legend(handles=handles, loc="lower right", fontsize=8, frameon=True, ncols=3)
    artists = {"bars": bars, "labels": labels, "targets": targets, "counter": counter, "exact": exact}
    update_backup_bars(artists, V, sweeps=0, change=np.zeros_like(V))
    return artists


def update_backup_bars(artists, V, sweeps, change):
    """Set bar heights, value labels, colours and the sweep counter, in place.

    ``change`` is |V_k − V_{k−1}| of the last sweep; the counter reports its maximum.
    """
    V = np.asarray(V, dtype=float)
    change = np.asarray(change, dtype=float)
    settled = np.abs(V - artists["exact"]) < 1e-9
    for bar, label, v, done in zip(artists["bars"], artists["labels"], V, settled):
        bar.set_height(v)
        bar.set_facecolor(_SETTLED if done else _MOVING)
        label.set_text(f"{v:.2f}")
        label.set_y(v + 0.03 if v >= 0 else v - 0.03)
        label.set_va("bottom" if v >= 0 else "top")
    text = f"sweep {sweeps}"
    if sweeps:
        text += f" · largest change {float(change.max()):.3g}"
    artists["counter"].set_text(text)

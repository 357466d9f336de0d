"""Drawing chapter 8's figure: the measured cliff cost against ε·H, ε·H² and the exact curve.

``draw_cliff_cost(ax, curves)`` draws one panel from a
:class:`lecture5.compounding.CliffCurves` and returns its artists;
``update_cliff_cost(artists, curves)`` changes them in place (line data,
error-bar segments and caps, the εH = 1 marker, the y-range), so a slider
never rebuilds the figure. ``cliff_cost_figure`` puts a linear panel (the
bend is visible) next to a log–log panel (slope 2 while εH ≪ 1, slope 1 once
εH ≫ 1).
"""

from __future__ import annotations

import numpy as np

from .style import COLORS, caption, new_figure

__all__ = ["draw_cliff_cost", "update_cliff_cost", "cliff_cost_figure", "update_cliff_cost_figure",
           "dynamic_artists", "CAPTION", "LINEAR_H_MAX", "LOG_Y_LIMITS"]

#: Right end of the linear panel, in steps (the chapter's question goes from 50 to 200).
LINEAR_H_MAX = 250
#: Fixed cost range of the log–log panel (steps).
LOG_Y_LIMITS = (1e-3, 5e3)

CAPTION = ("Measured cost (dots ± 1 standard error) follows the exact curve: quadratic like ε·H² "
           "while εH ≪ 1, then linear, since it can never exceed H.")

_STYLE = {
    "exact": dict(color=COLORS["blue"], lw=2.2, label="exact model cost J(ε, H)"),
    "naive": dict(color=COLORS["green"], lw=1.6, ls="-.", label="naive ε·H"),
    "bound": dict(color=COLORS["vermillion"], lw=1.6, ls="--", label="bound ε·H²"),
    "ceiling": dict(color=COLORS["grey"], lw=1.2, ls=":", label="ceiling: cost = H"),
}


def _in_view(curves, log):
    """Mask of the dense grid shown on this panel."""
    return np.ones_like(curves.horizon, dtype=bool) if log else curves.horizon <= LINEAR_H_MAX


def _measured_xy(curves):
    x = curves.h_measured.astype(float)
    if curves.mean is None:
        nan = np.full(x.shape, np.nan)
        return x, nan, nan
    return x, np.asarray(curves.mean, float), np.asarray(curves.sem, float)


def draw_cliff_cost(ax, curves, *, log: bool = False) -> dict:
    """Draw one panel; return its artists by name.

    Parameters
    ----------
    ax : matplotlib Axes
    curves : :class:`lecture5.compounding.CliffCurves`
    log : log–log axes over the whole grid (else linear axes up to ``LINEAR_H_MAX``)

    Returns
    -------
    dict with ``"exact"``, ``"naive"``, ``"bound"``, ``"ceiling"`` (Line2D),
    ``"measured"`` (the ErrorbarContainer), ``"crossover"`` (the εH = 1 line) and ``"ax"``.
    """
    view = _in_view(curves, log)
    h = curves.horizon[view]
    art = {"ax": ax, "log": log}
    for name in ("ceiling", "naive", "bound", "exact"):
        (art[name],) = ax.plot(h, getattr(curves, name)[view], **_STYLE[name])
    x, y, err = _measured_xy(curves)
    art["measured"] = ax.errorbar(x, y, yerr=err, fmt="o", ms=4.5, color=COLORS["black"],
                                  ecolor=COLORS["black"], elinewidth=1.4, capsize=3.5, zorder=5,
                                  label="measured (Monte Carlo ± 1 s.e.)")
    cross = 1.0 / curves.epsilon if curves.epsilon > 0 else np.inf
    art["crossover"] = ax.axvline(cross, color=COLORS["purple"], lw=1.2, alpha=0.85,
                                  label="εH = 1, i.e. H = 1/ε")
    if log:  # fixed limits: moving ε moves the curves, never the axes
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(0.8, max(h.max(), 1000) * 1.25)
        ax.set_ylim(*LOG_Y_LIMITS)
        ax.minorticks_off()  # decade ticks are enough to read slopes, and a third cheaper to draw
        ax.set_title("log–log: slope 2 (quadratic), then slope 1 (linear)", fontsize=10)
    else:
        ax.set_xlim(0, LINEAR_H_MAX)
        ax.set_ylim(0, LINEAR_H_MAX * 1.12)
        ax.set_title("linear axes: the curve bends upward, then straightens", fontsize=10)
    ax.set_xlabel("horizon H (steps)")
    ax.set_ylabel("cost (steps spent off the expert's states)")
    ax.grid(True, alpha=0.3, which="major")
    update_cliff_cost(art, curves)
    return art


def _set_errorbars(container, x, y, err):
    """Move an ErrorbarContainer in place: the markers, the vertical segments and the caps."""
    data_line, caplines, barcols = container.lines
    data_line.set_data(x, y)
    lo, hi = y - err, y + err
    if barcols:
        barcols[0].set_segments([np.array([[xi, a], [xi, b]]) for xi, a, b in zip(x, lo, hi)])
    if len(caplines) == 2:
        caplines[0].set_data(x, lo)
        caplines[1].set_data(x, hi)


def update_cliff_cost(artists: dict, curves) -> None:
    """Change one panel's artists in place to show ``curves`` (a new ε or new measurement)."""
    log = artists["log"]
    view = _in_view(curves, log)
    h = curves.horizon[view]
    for name in ("ceiling", "naive", "bound", "exact"):
        artists[name].set_data(h, getattr(curves, name)[view])
    _set_errorbars(artists["measured"], *_measured_xy(curves))
    cross = 1.0 / curves.epsilon if curves.epsilon > 0 else np.inf
    artists["crossover"].set_xdata([cross, cross])


def dynamic_artists(artists: dict) -> list:
    """The artists that move when ε or the measurement changes (for blitting); the rest is static.

    The ceiling (cost = H) does not depend on ε, so it stays in the background.
    """
    data_line, caplines, barcols = artists["measured"].lines
    return [artists[n] for n in ("naive", "bound", "exact")] + [
        data_line, *caplines, *barcols, artists["crossover"]]


def cliff_cost_figure(curves, *, text: str = CAPTION, width: float = 10.0, height: float = 4.0):
    """Two panels side by side (linear, log–log) with one legend and a caption.

    Returns ``(fig, axes, artists)`` where ``artists`` is a list of the two
    panels' artist dicts, for :func:`update_cliff_cost_figure`.
    """
    fig, axes = new_figure(width, height, ncols=2)
    artists = [draw_cliff_cost(axes[0], curves, log=False), draw_cliff_cost(axes[1], curves, log=True)]
    axes[1].legend(loc="lower right", fontsize=8, framealpha=0.9)
    caption(fig, text)
    return fig, axes, artists


def update_cliff_cost_figure(artists, curves) -> None:
    """Update both panels of :func:`cliff_cost_figure` in place."""
    for panel in artists:
        update_cliff_cost(panel, curves)

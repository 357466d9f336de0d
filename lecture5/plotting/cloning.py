"""Drawing for chapter 6 (behavior cloning): demonstrations, clone-vs-expert, and a slice of both policies.

Every function takes a matplotlib ``ax`` plus arrays and returns the artists it made.
"""

from __future__ import annotations

import numpy as np

from ..lane import LANE_HALF_WIDTH
from .style import BOUNDARIES, COLORS

__all__ = ["draw_demo_states", "draw_clone_vs_expert", "update_clone_vs_expert", "draw_policy_slice",
           "draw_clone_panels"]


def _shade_band(ax, band, *, axis="x", label="demonstrated band"):
    low, high = band
    span = ax.axvspan if axis == "x" else ax.axhspan
    return span(low, high, color=BOUNDARIES["band"]["color"], alpha=0.15, lw=0, label=label, zorder=0)


def draw_demo_states(ax, states, band=None):
    """Scatter the demonstrated states: offset (m) against heading (rad).

    Returns ``{"points": PathCollection, "band": Polygon or None}``.
    """
    S = np.asarray(states, dtype=float)
    band_artist = _shade_band(ax, band) if band is not None else None
    points = ax.scatter(S[:, 0], S[:, 1], s=6, color=COLORS["blue"], alpha=0.5, lw=0,
                        label=f"{len(S)} demonstrated states")
    ax.axvline(0.0, color=COLORS["grey"], lw=0.8, ls=":")
    ax.set_xlabel("lateral offset y from the lane centre (m)")
    ax.set_ylabel("heading θ (rad)")
    ax.legend(loc="upper right", fontsize=8, frameon=False)
    return {"points": points, "band": band_artist}


def _limits(values):
    lo, hi = float(np.min(values)), float(np.max(values))
    pad = 0.05 * max(hi - lo, 1e-9)
    return lo - pad, hi + pad


def draw_clone_vs_expert(ax, expert_actions, clone_actions, *, label="demo states"):
    """The clone's predicted steering against the expert's, one point per state.

    A perfect clone puts every point on the dashed diagonal y = x.

    Parameters
    ----------
    ax : matplotlib Axes
    expert_actions, clone_actions : array_like, shape (N,)
        Steering in rad/s, in the same order of states. ``clone_actions=None``
        (an exercise not done yet) draws an empty frame that says so.

    Returns
    -------
    dict with ``points`` (PathCollection) and ``diagonal`` (Line2D).
    """
    a = np.asarray(expert_actions, dtype=float).ravel()
    pending = clone_actions is None  # the exercise is not done yet: draw an empty frame that says so
    b = a[:0] if pending else np.asarray(clone_actions, dtype=float).ravel()
    if not pending and a.shape != b.shape:
        raise ValueError(f"expert_actions and clone_actions need the same length; got {a.size} and {b.size}")
    lo, hi = _limits(np.concatenate([a, b]))
    diagonal, = ax.plot([lo, hi], [lo, hi], color=COLORS["black"], lw=1, ls="--", label="perfect copy (y = x)")
    if pending:
        points = ax.scatter([], [], s=8, color=COLORS["vermillion"], label=label)
        ax.text(0.5, 0.5, "nothing to plot yet:\nfill in clone_actions (Exercise 6.2)", ha="center",
                va="center", transform=ax.transAxes, fontsize=10, color=COLORS["vermillion"])
    else:
        points = ax.scatter(a, b, s=8, color=COLORS["vermillion"], alpha=0.5, lw=0, label=label)
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("expert's steering a* (rad/s)")
    ax.set_ylabel("clone's steering π(s) (rad/s)")
    ax.legend(loc="upper left", fontsize=8, frameon=False)
    return {"points": points, "diagonal": diagonal}


def update_clone_vs_expert(artists, expert_actions, clone_actions):
    """Move the points of :func:`draw_clone_vs_expert` to new actions (limits are kept)."""
    a = np.asarray(expert_actions, dtype=float).ravel()
    b = np.asarray(clone_actions, dtype=float).ravel()
    artists["points"].set_offsets(np.column_stack([a, b]))
    return artists


def draw_policy_slice(ax, offsets, expert_actions, clone_actions, band, *, extra=None):
    """Steering against offset (heading 0) for the expert and the clone, over and beyond the band.

    ``extra`` may map a label to a further array of actions (e.g. a clone trained
    with recoveries), drawn dashed.

    Returns a dict of the Line2D artists by name, plus ``band`` and, where the offsets reach it,
    ``lane_edge`` (the first of the dashed lane-edge lines, in the colour of ``style.BOUNDARIES``).
    """
    y = np.asarray(offsets, dtype=float)
    band_artist = _shade_band(ax, band)
    out = {"band": band_artist}
    for sign in (-1.0, 1.0):   # the expert's kink: beyond the lane edge it also cancels the shoulder's push
        if y.min() <= sign * LANE_HALF_WIDTH <= y.max():
            edge = ax.axvline(sign * LANE_HALF_WIDTH, color=BOUNDARIES["lane_edge"]["color"], lw=1.3, ls="--",
                              label=BOUNDARIES["lane_edge"]["label"] if "lane_edge" not in out else None)
            out.setdefault("lane_edge", edge)
    out["expert"], = ax.plot(y, expert_actions, color=COLORS["black"], lw=2, label="expert a*(y, θ=0)")
    out["clone"], = ax.plot(y, clone_actions, color=COLORS["vermillion"], lw=2,
                            label="clone fit on the band")
    styles = [COLORS["blue"], COLORS["purple"]]
    for i, (name, actions) in enumerate((extra or {}).items()):
        out[name], = ax.plot(y, actions, color=styles[i % len(styles)], lw=2, ls="--", label=name)
    ax.axhline(0.0, color=COLORS["grey"], lw=0.8, ls=":")
    ax.set_xlabel("lateral offset y from the lane centre (m)")
    ax.set_ylabel("steering at heading 0 (rad/s)")
    ax.legend(loc="upper right", fontsize=8, frameon=False)
    return out


def draw_clone_panels(axes, expert_actions, panels: dict):
    """Clone-vs-expert scatters side by side, on common axes, one panel per clone.

    Parameters
    ----------
    axes : sequence of matplotlib Axes, one per entry of ``panels``
    expert_actions : array_like, shape (N,)
    panels : dict mapping a panel's name (its title) to the clone's actions, shape (N,)

    Returns
    -------
    dict mapping each panel's name to ``{"points", "diagonal"}``.
    """
    a = np.asarray(expert_actions, dtype=float).ravel()
    values = [np.asarray(v, dtype=float).ravel() for v in panels.values()]
    if len(axes) != len(values):
        raise ValueError(f"one axes per panel: got {len(axes)} axes and {len(values)} panels")
    if any(v.shape != a.shape for v in values):
        raise ValueError(f"every panel needs {a.size} actions, one per expert action")
    lo, hi = _limits(np.concatenate([a, *values]))
    out = {}
    for ax, (name, b) in zip(axes, zip(panels, values)):
        diagonal, = ax.plot([lo, hi], [lo, hi], color=COLORS["black"], lw=1, ls="--", label="y = x")
        points = ax.scatter(a, b, s=6, color=COLORS["vermillion"], alpha=0.4, lw=0)
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_aspect("equal", adjustable="box")
        ax.set_title(name, fontsize=10, loc="left")
        ax.set_xlabel("expert's steering a* (rad/s)")
        out[name] = {"points": points, "diagonal": diagonal}
    axes[0].set_ylabel("clone's steering π(s) (rad/s)")
    axes[0].legend(loc="upper left", fontsize=8, frameon=False)
    return out

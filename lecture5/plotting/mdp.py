"""Chapter 1's figure: one step of the MDP loop drawn as a ring.

State → policy → action → transition → (next) state, with the reward branching
off the action. :func:`draw_mdp_loop` returns the artists of every piece, and
:func:`highlight_piece` recolours one piece in place.
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

from .style import COLORS

__all__ = ["LOOP_PIECES", "draw_mdp_loop", "highlight_piece"]

#: The pieces of the loop: name → (symbol shown in the drawing, one-word role).
LOOP_PIECES = {
    "State": ("state $s_t$", "where the robot is"),
    "Policy": ("policy $\\pi(a\\,|\\,s_t)$", "picks an action"),
    "Action": ("action $a_t$", "left / stay / right"),
    "Transition": ("transition $p(s'\\,|\\,s_t,a_t)$", "lands on $s_{t+1}$"),
    "Reward": ("reward $r(s_t,a_t)$", "one number of score"),
}

# Positions: the four ring pieces at the compass points, the reward outside the ring.
_POSITIONS = {"State": (0.0, 1.05), "Policy": (1.3, 0.0), "Action": (0.0, -1.05),
              "Transition": (-1.3, 0.0), "Reward": (1.75, -1.35)}
_HALF_W, _HALF_H = 0.6, 0.22
# Arrows: (from, to, curvature, label). The transition arrow into State closes the loop.
_ARROWS = [("State", "Policy", -0.3, "feed in"), ("Policy", "Action", -0.3, "emit"),
           ("Action", "Transition", -0.3, "act"), ("Transition", "State", -0.3, "next state $s_{t+1}$"),
           ("Action", "Reward", 0.0, "collect")]

_IDLE_FACE = "#F2F2F2"
_IDLE_EDGE = COLORS["grey"]
_HOT_FACE = COLORS["orange"]
_HOT_EDGE = COLORS["vermillion"]


def draw_mdp_loop(ax):
    """Draw the ring; return ``{"boxes": {name: patch}, "labels": {name: text}, "arrows": {(a, b): patch}}``."""
    boxes, labels, arrows = {}, {}, {}
    for name, (x, y) in _POSITIONS.items():
        symbol, role = LOOP_PIECES[name]
        box = FancyBboxPatch((x - _HALF_W, y - _HALF_H), 2 * _HALF_W, 2 * _HALF_H, boxstyle="round,pad=0.04",
                             facecolor=_IDLE_FACE, edgecolor=_IDLE_EDGE, lw=1.2, zorder=2)
        ax.add_patch(box)
        boxes[name] = box
        labels[name] = ax.text(x, y + 0.05, symbol, ha="center", va="center", fontsize=10, zorder=3)
        ax.text(x, y - 0.12, role, ha="center", va="center", fontsize=8, color="#555555", zorder=3)
    for src, dst, rad, label in _ARROWS:
        start, end = _edge_points(src, dst)
        arrow = FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=16,
                                connectionstyle=f"arc3,rad={rad}", color=_IDLE_EDGE, lw=1.5, zorder=1)
        ax.add_patch(arrow)
        arrows[(src, dst)] = arrow
        mid = (np.asarray(start) + np.asarray(end)) / 2
        if rad:
            mid = mid * 1.3  # outside the ring, near the arc's apex
        else:
            mid = mid + np.array([-0.05, 0.14])  # above the straight arrow
        ax.text(mid[0], mid[1], label, ha="center", va="center", fontsize=8, color="#555555",
                style="italic")
    ax.text(0, 0, "one step\nt → t+1", ha="center", va="center", fontsize=9, color=COLORS["grey"])
    ax.set_xlim(-2.0, 2.45)
    ax.set_ylim(-1.7, 1.4)
    ax.set_aspect("equal")
    ax.set_axis_off()
    return {"boxes": boxes, "labels": labels, "arrows": arrows}


def _edge_points(src, dst):
    (x0, y0), (x1, y1) = _POSITIONS[src], _POSITIONS[dst]
    d = np.array([x1 - x0, y1 - y0])
    d /= np.linalg.norm(d)
    # Leave the boxes: step out of a slightly padded box along the direction.
    def out(v):
        return 1.0 / max(abs(v[0]) / (_HALF_W + 0.08), abs(v[1]) / (_HALF_H + 0.08))
    return (x0 + d[0] * out(d), y0 + d[1] * out(d)), (x1 - d[0] * out(d), y1 - d[1] * out(d))


def highlight_piece(artists, name: str | None):
    """Highlight piece ``name`` (and the arrows into it) in place; ``None`` clears every highlight."""
    if name is not None and name not in artists["boxes"]:
        raise ValueError(f"name must be one of {sorted(artists['boxes'])} or None; got {name!r}")
    for piece, box in artists["boxes"].items():
        hot = piece == name
        box.set_facecolor(_HOT_FACE if hot else _IDLE_FACE)
        box.set_edgecolor(_HOT_EDGE if hot else _IDLE_EDGE)
        box.set_linewidth(3.0 if hot else 1.2)
        artists["labels"][piece].set_fontweight("bold" if hot else "normal")
    for (src, dst), arrow in artists["arrows"].items():
        hot = dst == name
        arrow.set_color(_HOT_EDGE if hot else _IDLE_EDGE)
        arrow.set_linewidth(2.8 if hot else 1.5)
    return artists

"""Drawing for rollouts and returns: chapter 0's hallway trip (the hallway, each step's discounted
reward, the score against γ), chapter 2's sampled trajectories, and chapter 3's partial sums
of the return against their bound.

Each ``draw_…(ax, …)`` draws on an ``ax`` and returns its artists; the matching
``update_…(artists, …)`` changes those artists in place, so a widget can redraw without
rebuilding the figure.
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import FancyArrowPatch, Rectangle

from ..text import signed
from .style import COLORS, caption, new_figure

__all__ = ["draw_hallway", "update_hallway", "draw_step_bars", "update_step_bars", "draw_score_curve",
           "update_score_curve", "hallway_figure", "update_hallway_figure", "draw_trajectories",
           "draw_partial_sums"]


_TILE_FACE = "#F2F2F2"


def draw_hallway(ax, comparison, decimals: int = 3):
    """The tiles 0..n−1 (dock on the right), the robot on its start tile, and its trip as an arrow.

    The verdict above the tiles writes the scores with ``decimals`` decimals.
    """
    n = comparison.n_tiles
    tiles = []
    for i in range(n):
        face = COLORS["green"] if i == n - 1 else _TILE_FACE
        rect = Rectangle((i, 0), 0.94, 1, facecolor=face, edgecolor=COLORS["grey"], lw=1)
        ax.add_patch(rect)
        tiles.append(rect)
        label = "DOCK\n+1.0" if i == n - 1 else f"tile {i}"
        ax.text(i + 0.47, 0.18, label, ha="center", va="bottom", fontsize=8,
                color="white" if i == n - 1 else COLORS["black"])
    robot, = ax.plot([], [], marker="o", ms=14, color=COLORS["blue"], ls="none", zorder=4)
    arrow = FancyArrowPatch((0, 0), (1, 1), arrowstyle="-|>", mutation_scale=14,
                            color=COLORS["orange"], lw=2.2, zorder=3)
    ax.add_patch(arrow)
    verdict = ax.text(n / 2, 1.18, "", ha="center", va="bottom", fontsize=10, fontweight="bold")
    ax.set_xlim(-0.1, n + 0.05)
    ax.set_ylim(-0.05, 1.55)
    ax.set_axis_off()
    artists = {"tiles": tiles, "robot": robot, "arrow": arrow, "verdict": verdict}
    update_hallway(artists, comparison, decimals)
    return artists


def update_hallway(artists, comparison, decimals: int = 3):
    """Move the robot to ``comparison.start``, redraw the trip arrow and the verdict."""
    n, start = comparison.n_tiles, comparison.start
    artists["robot"].set_data([start + 0.47], [0.68])
    artists["arrow"].set_positions((start + 0.75, 0.68), (n - 1 + 0.2, 0.68))
    win = comparison.verdict
    text = {"go": "the trip pays: go to the dock", "stay": "staying put wins",
            "tie": "a tie: the break-even discount"}[win]
    artists["verdict"].set_text(f"γ = {comparison.gamma:.2f}:  go {signed(comparison.go, decimals)}  vs  stay "
                                f"{signed(comparison.stay, decimals)}  →  {text}")
    artists["verdict"].set_color(COLORS["blue"] if win == "go" else COLORS["vermillion"])
    return artists


def draw_step_bars(ax, comparison, max_steps: int | None = None, decimals: int = 3):
    """Bars of each step's reward r_t (outline) and its discounted worth γ^t r_t (filled).

    ``max_steps`` bars are made once (default: the longest trip, n_tiles − 1);
    steps the current trip does not take are hidden. The title writes the total score
    with ``decimals`` decimals.
    """
    max_steps = comparison.n_tiles - 1 if max_steps is None else int(max_steps)
    t = np.arange(max_steps)
    raw = ax.bar(t, np.zeros(max_steps), width=0.7, facecolor="none", edgecolor=COLORS["grey"],
                 lw=1.2, ls="--", label="reward $r_t$")
    weighted = ax.bar(t, np.zeros(max_steps), width=0.45, color=COLORS["blue"],
                      label="discounted $\\gamma^t r_t$")
    ax.axhline(0, color=COLORS["black"], lw=0.8)
    total = ax.set_title("", fontsize=10)
    ax.set_xticks(t)
    ax.set_xlim(-0.6, max_steps - 0.4)
    ax.set_ylim(-0.2, 1.4)  # room above the tallest bar (1.0) for the legend, which no bar may cover
    ax.set_xlabel("step t of the trip")
    ax.set_ylabel("reward (battery units)")
    ax.legend(loc="upper center", ncols=2, fontsize=8, frameon=False)
    artists = {"raw": raw, "weighted": weighted, "total": total}
    update_step_bars(artists, comparison, decimals)
    return artists


def update_step_bars(artists, comparison, decimals: int = 3):
    """Set the bar heights to the trip's r_t and γ^t r_t, and the total-score text."""
    T = comparison.rewards.size
    for t, (raw, w) in enumerate(zip(artists["raw"], artists["weighted"])):
        shown = t < T
        raw.set_visible(shown)
        w.set_visible(shown)
        if shown:
            raw.set_height(comparison.rewards[t])
            w.set_height(comparison.weighted[t])
            w.set_color(COLORS["blue"] if comparison.weighted[t] >= 0 else COLORS["vermillion"])
    artists["total"].set_text(f"total score G = Σₜ γᵗ rₜ = {signed(comparison.go, decimals)}")
    return artists


def draw_score_curve(ax, gammas, curve, comparison):
    """G_go(γ) against γ, the stay-put score 0, and a marker at the current γ."""
    go_line, = ax.plot(gammas, curve, color=COLORS["blue"], lw=2, label="go to the dock")
    ax.axhline(0, color=COLORS["vermillion"], lw=2, ls="--", label="stay put (0 forever)")
    marker, = ax.plot([comparison.gamma], [comparison.go], marker="o", ms=8, color=COLORS["orange"],
                      ls="none", zorder=4, label="current γ")
    vline = ax.axvline(comparison.gamma, color=COLORS["orange"], lw=1, alpha=0.6)
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.15, 1.1)  # from tile 4 the curve is 1.0 for every γ
    ax.set_xlabel("discount γ (unitless)")
    ax.set_ylabel("score G (battery units)")
    ax.set_title(f"score against γ, from tile {comparison.start}", fontsize=10)
    ax.legend(loc="center left", fontsize=8, frameon=False)  # no start tile's curve passes there
    return {"title": ax.title, "go_line": go_line, "marker": marker, "vline": vline}


def update_score_curve(artists, comparison, gammas=None, curve=None):
    """Move the marker to the current γ; replace the curve when the start tile changed."""
    if curve is not None:
        artists["go_line"].set_data(gammas, curve)
        artists["title"].set_text(f"score against γ, from tile {comparison.start}")
    artists["marker"].set_data([comparison.gamma], [comparison.go])
    artists["vline"].set_xdata([comparison.gamma, comparison.gamma])
    return artists


def hallway_figure(comparison, gammas, curve, decimals: int = 3):
    """The whole chapter-0 figure: hallway on top, step bars and score curve below.

    Scores are written with ``decimals`` decimals. Returns ``(fig, artists)`` where
    ``artists`` has keys ``"hallway"``, ``"bars"``, ``"curve"``.
    """
    fig, axes = new_figure(8.6, 5.4, nrows=2, ncols=2, gridspec_kw={"height_ratios": [1, 2.2]})
    grid = axes[0, 0].get_gridspec()
    axes[0, 0].remove()
    axes[0, 1].remove()
    top = fig.add_subplot(grid[0, :])
    artists = {"hallway": draw_hallway(top, comparison, decimals),
               "bars": draw_step_bars(axes[1, 0], comparison, decimals=decimals),
               "curve": draw_score_curve(axes[1, 1], gammas, curve, comparison)}
    caption(fig, "Filled bars shrink as γᵗ falls; the trip pays where the blue curve rises above the dashed stay-put line.")
    return fig, artists


def update_hallway_figure(artists, comparison, gammas=None, curve=None, decimals: int = 3):
    """Update every artist of :func:`hallway_figure` in place (scores to ``decimals`` decimals)."""
    update_hallway(artists["hallway"], comparison, decimals)
    update_step_bars(artists["bars"], comparison, decimals)
    update_score_curve(artists["curve"], comparison, gammas, curve)
    return artists


_CYCLE = ["blue", "orange", "green", "purple", "sky", "vermillion", "black", "yellow"]


def draw_trajectories(ax, trajectories, n_tiles: int, labels=None, horizon: int | None = None):
    """Draw each trajectory's states s_0, s_1, ... as a line of tile against time step.

    Parameters
    ----------
    ax : matplotlib Axes
    trajectories : sequence of :class:`lecture5.Trajectory` (or of state sequences)
    n_tiles : int
        Number of tiles; the last one is the dock, shaded.
    labels : sequence of str, optional
        One legend entry per trajectory.
    horizon : int, optional
        Draw a dotted line where a finite horizon T cuts the episode.

    Returns
    -------
    list of Line2D, one per trajectory
    """
    lines = []
    k = len(trajectories)
    for i, traj in enumerate(trajectories):
        states = np.asarray(getattr(traj, "states", traj), dtype=float)
        offset = (i - (k - 1) / 2) * 0.09  # small vertical offset so overlapping paths stay visible
        colour = COLORS[_CYCLE[i % len(_CYCLE)]]
        line, = ax.plot(np.arange(states.size), states + offset, marker="o", ms=4, lw=1.6,
                        color=colour, label=None if labels is None else labels[i])
        if states.size and states[-1] == n_tiles - 1:
            ax.plot([states.size - 1], [states[-1] + offset], marker="*", ms=12, color=colour)
        lines.append(line)
    ax.axhspan(n_tiles - 1.4, n_tiles - 0.6, color=COLORS["green"], alpha=0.15, lw=0)
    ax.text(0.01, n_tiles - 1, " dock", va="center", ha="left", fontsize=8, color=COLORS["green"],
            transform=ax.get_yaxis_transform())
    if horizon is not None:
        ax.axvline(horizon, color=COLORS["grey"], ls=":", lw=1.5)
        ax.text(horizon, -0.45, f" horizon T = {horizon}", fontsize=8, color=COLORS["grey"], va="bottom")
    ax.set_yticks(range(n_tiles))
    ax.set_ylim(-0.6, n_tiles - 0.4)
    ax.set_xlabel("time step t")
    ax.set_ylabel("tile $s_t$ (index)")
    if labels is not None:
        ax.legend(loc="lower right", fontsize=8, frameon=False)
    return lines


_LINE_COLORS = (COLORS["blue"], COLORS["orange"], COLORS["green"], COLORS["vermillion"], COLORS["purple"])


def draw_partial_sums(ax, curves: dict, bounds: dict, r_max: float = 1.0):
    """Plot partial sums S_T of a constant reward, one line per γ, with the bound as a dashed line.

    Parameters
    ----------
    ax : matplotlib Axes
    curves : dict
        ``{gamma: partial_sums}``, arrays of S_T for T = 1, 2, ... (from
        :func:`lecture5.returns.partial_sums`).
    bounds : dict
        ``{gamma: r_max / (1 - gamma)}`` (from :func:`lecture5.return_bound`);
        infinite bounds are not drawn.

    Returns
    -------
    dict with ``lines`` and ``bounds``: the artists, keyed by γ.
    """
    lines, bound_lines = {}, {}
    for i, (gamma, sums) in enumerate(curves.items()):
        color = _LINE_COLORS[i % len(_LINE_COLORS)]
        steps = range(1, len(sums) + 1)
        (lines[gamma],) = ax.plot(steps, sums, color=color, lw=2, label=f"γ = {gamma:g}")
        bound = bounds.get(gamma, float("inf"))
        if bound != float("inf"):
            bound_lines[gamma] = ax.axhline(bound, color=color, ls="--", lw=1)
            ax.annotate(f"bound {bound:.3g}", xy=(len(sums), bound), xytext=(-4, 3),
                        textcoords="offset points", ha="right", va="bottom", fontsize=8, color=color)
    ax.set_xlabel("steps kept, T")
    ax.set_ylabel(f"partial sum of γ$^t$·{r_max:g} (reward units)")
    ax.set_xlim(0, max(len(s) for s in curves.values()) + 1)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8, frameon=False)
    return {"lines": lines, "bounds": bound_lines}

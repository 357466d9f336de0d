"""Chapter 2's figure: sampled trajectories of a policy, as tile against time step."""

from __future__ import annotations

import numpy as np

from .style import COLORS

__all__ = ["draw_trajectories"]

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

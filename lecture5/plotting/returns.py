"""Drawing for chapter 3: partial sums of the discounted return against their bound."""

from __future__ import annotations

from .style import COLORS

__all__ = ["draw_partial_sums"]

_LINE_COLORS = (COLORS["blue"], COLORS["orange"], COLORS["green"], COLORS["vermillion"], COLORS["purple"])


def draw_partial_sums(ax, curves: dict, bounds: dict, r_max: float = 1.0):
    """Plot partial sums S_T of a constant reward, one line per γ, with the bound as a dashed line.

    Parameters
    ----------
    ax : matplotlib Axes
    curves : dict
        ``{gamma: partial_sums}``, arrays of S_T for T = 1, 2, ... (from
        :func:`lecture5.value_sims.partial_sums`).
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

"""Drawing for policy evaluation: the hallway's values V^π(s) as a heat strip and Q^π(s, a) as a
grid (chapter 4), a Monte Carlo estimate converging to the exact value, and the backup
stepper's values as labelled bars (chapter 5).
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import Patch

from .style import COLORS

__all__ = ["VALUE_CMAP", "draw_value_tiles", "update_value_tiles", "draw_q_grid", "update_q_grid",
           "draw_mc_convergence", "draw_backup_bars", "update_backup_bars"]


#: Perceptually uniform and readable with the common colour-vision deficiencies.
VALUE_CMAP = "cividis"


def _text_color(image, value):
    """White on the dark end of the colour map, black on the light end."""
    return "white" if image.norm(value) < 0.55 else "black"


def _grid_texts(ax, image, values, fmt):
    texts = np.empty(values.shape, dtype=object)
    for (i, j), v in np.ndenumerate(values):
        texts[i, j] = ax.text(j, i, fmt.format(v), ha="center", va="center", fontsize=10,
                              color=_text_color(image, v))
    return texts


def _set_grid_texts(image, texts, values, fmt, hidden=None):
    for (i, j), v in np.ndenumerate(values):
        t = texts[i, j]
        t.set_text("" if hidden is not None and hidden[i, j] else fmt.format(v))
        t.set_color(_text_color(image, v))


def draw_value_tiles(ax, V, names, vmin=-0.5, vmax=1.0, fmt="{:.3f}"):
    """V(s) as one row of coloured tiles with the value printed in each tile.

    Returns a dict of artists: ``image`` (the AxesImage whose data is V as a
    1 × S array) and ``texts`` (a 1 × S object array of Text), for
    :func:`update_value_tiles`.
    """
    V = np.asarray(V, dtype=float)[None, :]
    image = ax.imshow(V, cmap=VALUE_CMAP, vmin=vmin, vmax=vmax, aspect="auto")
    texts = _grid_texts(ax, image, V, fmt)
    ax.set_xticks(range(V.shape[1]), [n.replace("tile ", "") for n in names])
    ax.set_yticks([])
    ax.set_xlabel("tile (dock on the right)")
    ax.set_title("V$^π$(s): expected discounted return from each tile (reward units)", fontsize=10)
    return {"image": image, "texts": texts, "fmt": fmt}


def update_value_tiles(artists, V):
    """Put new values into the tiles drawn by :func:`draw_value_tiles`, in place."""
    V = np.asarray(V, dtype=float)[None, :]
    artists["image"].set_data(V)
    _set_grid_texts(artists["image"], artists["texts"], V, artists["fmt"])


def draw_q_grid(ax, Q, state_names, action_names, vmin=-0.5, vmax=1.0, fmt="{:.2f}"):
    """Q(s, a) as a grid: one row per action, one column per state.

    ``Q`` has shape (S, A); it is drawn transposed so that its columns line up
    with the tiles of :func:`draw_value_tiles`. Returns ``image`` and ``texts``.
    """
    QT = np.asarray(Q, dtype=float).T
    image = ax.imshow(QT, cmap=VALUE_CMAP, vmin=vmin, vmax=vmax, aspect="auto")
    texts = _grid_texts(ax, image, QT, fmt)
    ax.set_xticks(range(QT.shape[1]), [n.replace("tile ", "") for n in state_names])
    ax.set_yticks(range(QT.shape[0]), [f"{a} first" for a in action_names])
    ax.set_xlabel("tile (dock on the right)")
    ax.set_title("Q$^π$(s, a): take action a once, then follow π (reward units)", fontsize=10)
    return {"image": image, "texts": texts, "fmt": fmt}


def update_q_grid(artists, Q):
    """Put new action values into the grid drawn by :func:`draw_q_grid`, in place."""
    QT = np.asarray(Q, dtype=float).T
    artists["image"].set_data(QT)
    _set_grid_texts(artists["image"], artists["texts"], QT, artists["fmt"])


def draw_mc_convergence(ax, running_mean, se, exact):
    """A running Monte Carlo estimate with a ±2 standard-error band, against the exact value."""
    running_mean = np.asarray(running_mean, dtype=float)
    se = np.nan_to_num(np.asarray(se, dtype=float), nan=0.0)
    n = np.arange(1, running_mean.size + 1)
    band = ax.fill_between(n, running_mean - 2 * se, running_mean + 2 * se, color=COLORS["sky"],
                           alpha=0.35, lw=0, label="± 2 standard errors")
    (line,) = ax.plot(n, running_mean, color=COLORS["blue"], lw=1.8, label="average of sampled returns")
    exact_line = ax.axhline(exact, color=COLORS["vermillion"], ls="--", lw=1.5,
                            label=f"exact V$^π$ = {exact:.3f}")
    ax.set_xscale("log")
    ax.set_xlabel("episodes averaged (log scale)")
    ax.set_ylabel("estimate of V$^π$(s) (reward units)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8, frameon=False)
    return {"line": line, "band": band, "exact": exact_line}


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

"""Callback timings of the chapter 0-2 widgets, measured side by side in one run.

* hallway γ slider: the widget's blitted redraw (restore the still background,
  draw the moving artists, encode the PNG) against a full ``savefig`` of the
  same, already-updated figure — the redraw the widget would pay without blitting;
* hallway start-tile slider (also replaces the score curve);
* MDP-loop button click (recolour one piece, full re-render).

Target (docs/authoring.md): median slider callback under 50 ms.
"""

from __future__ import annotations

import io
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

import lecture5 as l5  # noqa: E402
from lecture5.plotting import returns as returns_plot  # noqa: E402
from lecture5.widgets.returns import hallway_widget  # noqa: E402
from lecture5.widgets.mdp import mdp_loop_widget  # noqa: E402


def _median_ms(samples):
    return 1000 * statistics.median(samples)


def main(repeats: int = 25) -> None:
    t0 = time.perf_counter()
    w = hallway_widget(gamma=0.5)
    print(f"hallway widget build: {1000 * (time.perf_counter() - t0):.0f} ms")
    gammas = np.linspace(0.05, 0.99, repeats).round(2)

    blit, full = [], []
    for g in gammas:
        t = time.perf_counter()
        w.gamma_slider.value = float(g)          # the widget's own callback (blitted)
        blit.append(time.perf_counter() - t)
        t = time.perf_counter()                  # the same update, rendered from scratch
        returns_plot.update_hallway_figure(w.artists, l5.returns.compare_trip(float(g)))
        w.figure.savefig(io.BytesIO(), format="png", dpi=80)
        full.append(time.perf_counter() - t)
    print(f"hallway gamma slider, blitted callback: median {_median_ms(blit):6.1f} ms over {repeats}")
    print(f"hallway gamma slider, full savefig:     median {_median_ms(full):6.1f} ms over {repeats}")
    print(f"blitted / full: {statistics.median(blit) / statistics.median(full):.2f}")

    w = hallway_widget(gamma=0.8)
    start = []
    for k in range(repeats):
        t = time.perf_counter()
        w.start_slider.value = k % 5
        start.append(time.perf_counter() - t)
    print(f"hallway start-tile slider callback:     median {_median_ms(start):6.1f} ms over {repeats}")

    loop = mdp_loop_widget()
    names = list(loop.buttons)
    clicks = []
    for k in range(repeats):
        t = time.perf_counter()
        loop.buttons[names[k % len(names)]].click()
        clicks.append(time.perf_counter() - t)
    print(f"MDP-loop button click:                  median {_median_ms(clicks):6.1f} ms over {repeats}")


if __name__ == "__main__":
    main()

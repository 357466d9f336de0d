"""Callback times of chapter 8's cliff-cost widget (ε slider, episodes dropdown, Resample button).

For each control it prints the median and 90th percentile of one callback as the
student triggers it (Monte Carlo at 13 horizons + in-place artist update +
blitted PNG), split into its parts, next to what the same redraw costs without
blitting (a full Agg re-render of the figure) and what rebuilding the widget
from scratch costs, all measured side by side in the same run. Chapter 10 has
no widget; its static ladder figure is timed for completeness.
Target (docs/authoring.md): median redraw under 50 ms.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import matplotlib  # noqa: E402

from _timing import line, times  # noqa: E402

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

import lecture5 as l5  # noqa: E402
from lecture5.plotting import style  # noqa: E402
from lecture5.plotting.compounding import update_cliff_cost_figure  # noqa: E402
from lecture5.plotting.ladder import draw_ladder  # noqa: E402
from lecture5.widgets._blit import encode_png  # noqa: E402
from lecture5.widgets.compounding import cliff_cost_widget  # noqa: E402


def bench_cliff_widget(repeats=30):
    box = cliff_cost_widget(epsilon=0.02, n_episodes=1000)
    eps = np.geomspace(0.003, 0.25, repeats)
    horizons = box.curves.h_measured

    def slider(i):
        box.epsilon_slider.value = float(eps[i])

    def maths(i):
        l5.compounding.cliff_curves(float(eps[i]), horizons, 1000, rng=np.random.default_rng(0))

    def artists(i):
        update_cliff_cost_figure(box.artists, l5.compounding.cliff_curves(float(eps[i]), horizons, 1000,
                                                                      rng=np.random.default_rng(0)))

    def blit(i):
        box.image.refresh()

    def full(i):
        box.image.full_refresh()

    frame = np.full((int(box.figure.bbox.height), int(box.figure.bbox.width), 3), 255, np.uint8)

    def reference(i):  # fixed work, to read the timings against the machine's current load
        encode_png(frame)

    print("Chapter 8 · cliff-cost widget (13 horizons, two panels)")
    ref = line("reference: PNG-encode a blank frame of the same size", times(reference, repeats))
    med = line("ε slider callback (maths + artists + blitted PNG)", times(slider, repeats))
    line("ε slider callback, CPU time", times(slider, repeats, clock=time.process_time))
    line("  maths only (Monte Carlo + exact curves)", times(maths, repeats))
    line("  maths + in-place artist update", times(artists, repeats))
    line("  blitted PNG only", times(blit, repeats))
    full_ms = line("  full Agg re-render instead (no blitting)", times(full, max(repeats // 3, 5)))
    box.image.refresh()
    episodes = [10000, 1000, 100] * (repeats // 3)
    line("episodes dropdown callback (100 / 1000 / 10000 per dot)",
          times(lambda i: setattr(box.episodes_dropdown, "value", episodes[i]), len(episodes)))
    box.episodes_dropdown.value = 1000
    line("Resample button callback (a new Monte Carlo draw)", times(lambda i: box.resample_button.click(), repeats))

    def rebuild(i):
        fresh = cliff_cost_widget(epsilon=float(eps[i]))
        plt.close(fresh.figure)

    rebuild_ms = line("rebuild the whole widget instead", times(rebuild, 4))
    print(f"ratio slider callback / reference: {med / ref:5.1f}x (load-independent size of the callback)")
    print(f"ratio full re-render / blitted callback: {full_ms / med:5.1f}x;  rebuild / callback: "
          f"{rebuild_ms / med:5.1f}x;  target median < 50 ms: {'met' if med < 50 else 'NOT met'}")
    plt.close(box.figure)


def bench_ladder(repeats=5):
    def draw(i):
        fig, ax = style.new_figure(7.5, 6.2)
        draw_ladder(ax)
        fig.canvas.draw()
        plt.close(fig)

    print("Chapter 10 · ladder figure (static)")
    line("draw the ladder figure once", times(draw, repeats))


if __name__ == "__main__":
    bench_cliff_widget()
    bench_ladder()

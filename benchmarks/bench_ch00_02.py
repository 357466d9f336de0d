"""Callback timings of the chapter 0-2 widgets, measured side by side in one run.

* hallway γ slider: the widget's blitted redraw (restore the still background,
  draw the moving artists, encode the PNG) against a full ``savefig`` of the
  same, already-updated figure — the redraw the widget would pay without blitting;
* hallway start-tile slider (also replaces the score curve): the widget's
  blitted callback against the full redraw it used to do (the same update,
  then the background re-rendered before the blit), interleaved sample by sample;
* MDP-loop button click (recolour one piece, full re-render).

Wall times include waiting for a shared CPU; CPU times are this process's own
work. Target (docs/authoring.md): median slider callback under 50 ms.
"""

from __future__ import annotations

import io
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402
from _timing import line, side_by_side, times, wall_cpu_lines  # noqa: E402

import lecture5 as l5  # noqa: E402
from lecture5.plotting import returns as returns_plot  # noqa: E402
from lecture5.widgets.mdp import mdp_loop_widget  # noqa: E402
from lecture5.widgets.returns import hallway_widget  # noqa: E402


def bench_gamma(repeats: int) -> None:
    w = hallway_widget(gamma=0.5)
    gammas = np.linspace(0.05, 0.99, repeats).round(2)

    def blitted(i):
        w.gamma_slider.value = float(gammas[i])      # the widget's own callback (blitted)

    def full(i):                                     # the same update, rendered from scratch
        returns_plot.update_hallway_figure(w.artists, l5.returns.compare_trip(float(gammas[i])))
        w.figure.savefig(io.BytesIO(), format="png", dpi=80)

    timed = side_by_side({"blitted": blitted, "full": full}, repeats)
    fast, _ = wall_cpu_lines("hallway γ slider, blitted callback", timed["blitted"])
    slow, _ = wall_cpu_lines("hallway γ slider, full savefig instead", timed["full"])
    print(f"blitted / full (wall): {fast / slow:.2f}")


def bench_start(repeats: int) -> None:
    w = hallway_widget(gamma=0.8)
    gammas = np.linspace(0.0, 1.0, 201)

    def blitted(i):
        w.start_slider.value = (i + 1) % 5           # the widget's own callback: 1, 2, 3, 4, 0, 1, ...

    def full_redraw(i):                              # the same tile, the way the callback used to draw it
        start = (i + 1) % 5
        comparison = l5.returns.compare_trip(0.8, start)
        returns_plot.update_hallway_figure(w.artists, comparison, gammas,
                                           l5.returns.go_return_curve(gammas, start))
        w.image.refresh_all()

    timed = side_by_side({"blitted": blitted, "full": full_redraw}, repeats)
    fast, fast_cpu = wall_cpu_lines("hallway start-tile slider callback", timed["blitted"])
    slow, slow_cpu = wall_cpu_lines("hallway start tile, full redraw instead", timed["full"])
    print(f"blitted / full redraw: {fast / slow:.2f} wall, {fast_cpu / slow_cpu:.2f} CPU")


def main(repeats: int = 25) -> None:
    t0 = time.perf_counter()
    hallway_widget(gamma=0.5)
    print(f"hallway widget build: {1000 * (time.perf_counter() - t0):.0f} ms")
    bench_gamma(repeats)
    bench_start(repeats)
    loop = mdp_loop_widget()
    names = list(loop.buttons)

    def click(k):
        loop.buttons[names[k % len(names)]].click()

    line("MDP-loop button click (wall)", times(click, repeats))
    line("MDP-loop button click (CPU)", times(click, repeats, clock=time.process_time))


if __name__ == "__main__":
    main()

"""Callback times of Simulation 3 (γ slider over the value heat strip) and Simulation 4 (backup stepper).

For each widget it prints the median and 90th percentile of one callback as the
student triggers it (maths + in-place artist update + PNG re-render), split into
its parts, next to the cost of rebuilding the figure from scratch, measured
side by side in the same run. Targets (docs/authoring.md): median under 50 ms.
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
from lecture5.plotting.evaluation import update_q_grid, update_value_tiles  # noqa: E402
from lecture5.widgets.evaluation import backup_stepper_widget, value_heatmap_widget  # noqa: E402


def bench_value_heatmap(repeats=40):
    box = value_heatmap_widget()
    gammas = np.linspace(0.05, 0.99, repeats)
    mdp, policy = box.mdp, box.policy

    def slider(i):
        box.gamma_slider.value = float(gammas[i])

    def maths(i):
        V = l5.evaluate_exact(mdp, policy, float(gammas[i]))
        l5.q_values(mdp, V, float(gammas[i]))

    def artists(i):
        g = float(gammas[i])
        V = l5.evaluate_exact(mdp, policy, g)
        update_value_tiles(box.artists["V"], V)
        update_q_grid(box.artists["Q"], l5.q_values(mdp, V, g))

    def rebuild(i):
        fresh = value_heatmap_widget(gamma=float(gammas[i]))
        plt.close(fresh.figure)

    print("Simulation 3 · value heat strip + Q grid, γ slider")
    full = line("  slider callback (solve + update + re-render)", times(slider, repeats))
    line("  slider callback, CPU time", times(slider, repeats, clock=time.process_time))
    line("    of which: exact solve + Q", times(maths, repeats))
    line("    of which: solve + in-place artist update", times(artists, repeats))
    slow = line("  rebuild the whole widget instead", times(rebuild, max(5, repeats // 4)))
    print(f"  in-place callback is {slow / full:.1f}x faster than a rebuild")
    plt.close(box.figure)


def bench_backup_stepper(repeats=40):
    box = backup_stepper_widget(n_tiles=10)

    def click(i):
        if i % 20 == 0:
            box.reset_button.click()
        else:
            box.backup_button.click()

    def step(i):
        box.stepper.step()

    def rebuild(i):
        fresh = backup_stepper_widget(n_tiles=10)
        plt.close(fresh.figure)

    print("Simulation 4 · backup stepper, 10 tiles")
    full = line("  button callback (sweep + update + re-render)", times(click, repeats))
    line("  button callback, CPU time", times(click, repeats, clock=time.process_time))
    line("    of which: one sweep (BackupStepper.step)", times(step, repeats))
    slow = line("  rebuild the whole widget instead", times(rebuild, max(5, repeats // 4)))
    print(f"  in-place callback is {slow / full:.1f}x faster than a rebuild")
    plt.close(box.figure)


def main():
    import os

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"bench_ch03_05: {os.cpu_count()} CPUs, 1-minute load average {load:.1f} "
          "(timings scale with it; compare the ratios)")
    bench_value_heatmap()
    bench_backup_stepper()


if __name__ == "__main__":
    main()

"""Callback times of Simulation 5 (the cliff walk, chapter 7) and the cost of its computations.

Prints plain lines. Every ratio is measured side by side in this run:

* the step-slider redraw (blitted: only paths, dots and title are redrawn),
  against a full ``fig.savefig`` of the same figure (what an unblitted refresh costs);
* a whole new episode on Run (three policies in one batched rollout, plus one redraw), and on the ε slider;
* the pure computations: fitting both clones, one rollout, and the 300-episode
  recovery comparison that chapter 7 prints.
"""

from __future__ import annotations

import io
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import matplotlib  # noqa: E402

matplotlib.use("Agg")

import lecture5 as l5  # noqa: E402
from lecture5.widgets.cliffwalk import cliff_walk_widget  # noqa: E402


class Timing:
    """Median wall time and median CPU time of this process, in ms."""

    def __init__(self, wall, cpu):
        self.wall, self.cpu = wall, cpu

    def __str__(self):
        return f"{self.wall:.1f} ms wall, {self.cpu:.1f} ms CPU"


def median_ms(fn, repeat: int = 15) -> Timing:
    walls, cpus = [], []
    for i in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        fn(i)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return Timing(1000.0 * statistics.median(walls), 1000.0 * statistics.median(cpus))


def main() -> None:
    t0 = time.perf_counter()
    cliff_walk_widget(epsilon=0.05, seed=2)   # the first one also imports pyplot and builds font caches
    first = 1000.0 * (time.perf_counter() - t0)
    build = median_ms(lambda i: cliff_walk_widget(epsilon=0.05, seed=2, show_recovery=True), repeat=3)
    box = cliff_walk_widget(epsilon=0.05, seed=2, show_recovery=True)

    def slide(i):
        box.step_slider.value = (37 * i + 11) % 201

    def run(i):
        box.seed_box.value = 100 + i
        box.run_button.click()

    def epsilon(i):
        box.epsilon_slider.value = 0.02 + 0.01 * (i % 20)

    def full_savefig(i):
        box.figure.savefig(io.BytesIO(), format="png", dpi=90)

    redraw = median_ms(slide)
    full = median_ms(full_savefig)
    episode = median_ms(run)
    eps = median_ms(epsilon)
    world = l5.cliffwalk.make_world(0)
    fit = median_ms(lambda i: l5.cliffwalk.make_world(i), repeat=5)
    one = median_ms(lambda i: l5.cliffwalk.run_episode(world, 0.1, seed=i))
    compare = median_ms(lambda i: l5.cliffwalk.compare_recovery(world, epsilons=(0.01, 0.02, 0.05, 0.1, 0.2),
                                                             n_episodes=300), repeat=3)

    print(f"cliff walk widget build: first {first:.0f} ms wall (with imports), then median {build}")
    print(f"cliff walk step-slider redraw (blitted), median: {redraw} (target < 50 ms)")
    print(f"cliff walk full savefig of the same figure, median: {full} "
          f"(blitting is {full.cpu / redraw.cpu:.1f}x less CPU)")
    print(f"cliff walk Run = new episode (3 policies, one rollout + redraw), median: {episode} (target < 200 ms)")
    print(f"cliff walk eps slider = new episode, median: {eps} (target < 200 ms)")
    print(f"make_world (demos + two least-squares clones), median: {fit}")
    print(f"one 200-step rollout, median: {one}")
    print(f"compare_recovery, 5 eps x 300 episodes x 3 policies, median: {compare}")
    print("(wall times include waiting for a shared CPU; CPU times are this process's own work)")


if __name__ == "__main__":
    main()

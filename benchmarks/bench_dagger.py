"""Callback times of chapter 9's DAgger simulation (ε slider, DAgger-rounds slider, Next seed, expert box).

For each control it prints the median and 90th percentile of one callback as the student triggers it,
wall and CPU time, next to what the same redraw costs without blitting (a full Agg re-render) and what
rebuilding the widget costs, measured side by side in the same run. The ε callback is the heavy one: it
retrains DAgger at the new ε (every round of the slider) and re-measures the learners; its parts are
timed too. The library's chapter measurement (``compare_learners``, what the notebook prints) is timed
last. Target (docs/authoring.md): median redraw under 50 ms.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import matplotlib  # noqa: E402

from _timing import line, side_by_side, wall_cpu_lines  # noqa: E402

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from lecture5 import dagger  # noqa: E402
from lecture5.lane import LanePolicy  # noqa: E402
from lecture5.widgets.dagger import MAX_ROUNDS, TRAIN_SEED, WIDGET_EPISODES, WIDGET_HORIZONS, dagger_widget  # noqa: E402


def bench_dagger_widget(repeats=24):
    box = dagger_widget(epsilon=0.05, rounds=3, seed=2)
    world = box.world
    # distinct ε values, so every ε callback retrains (no value is visited twice in a row)
    eps = [round(e, 2) for e in np.resize(np.arange(0.01, 0.21, 0.01), repeats)]
    rounds = [(i % MAX_ROUNDS) + (1 if i % MAX_ROUNDS == 3 else 0) for i in range(repeats)]

    print("Chapter 9 · DAgger widget (road + cost curves, two panels)")
    timed = side_by_side({
        "eps": lambda i: setattr(box.epsilon_slider, "value", eps[i]),
        "rounds": lambda i: setattr(box.rounds_slider, "value", rounds[i]),
        "next": lambda i: box.next_button.click(),
        "expert": lambda i: setattr(box.expert_box, "value", not box.expert_box.value),
    }, repeats)
    med_eps, _ = wall_cpu_lines("ε slider callback (retrain + measure + redraw)", timed["eps"])
    med_rounds, _ = wall_cpu_lines("DAgger-rounds slider callback", timed["rounds"])
    med_next, _ = wall_cpu_lines("Next seed button callback (new kicks)", timed["next"])
    wall_cpu_lines("expert checkbox callback", timed["expert"])

    def train(i):
        dagger.dagger(eps[i], MAX_ROUNDS, rng=np.random.default_rng(TRAIN_SEED), demos=world.demos)

    run = dagger.dagger(0.05, MAX_ROUNDS, rng=np.random.default_rng(TRAIN_SEED), demos=world.demos)
    fixed = {**world.policies, "dagger 3": LanePolicy.linear(run.weights[3])}

    def measure(i):
        dagger.learner_costs(fixed, eps[i], WIDGET_HORIZONS, world.band, WIDGET_EPISODES, seed=0)

    line(f"  DAgger training alone ({MAX_ROUNDS} rounds)", [t for t in side_by_side({"t": train}, 10)["t"][0]])
    line("  measuring 4 learners alone", side_by_side({"m": measure}, 10)["m"][0])
    parts = side_by_side({"blit": lambda i: box.image.refresh(), "full": lambda i: box.image.full_refresh()}, 12)
    blit_ms = line("  blitted PNG only", parts["blit"][0])
    full_ms = line("  full Agg re-render instead (no blitting)", parts["full"][0])
    box.image.refresh()

    def rebuild(i):
        fresh = dagger_widget(epsilon=eps[i])
        plt.close(fresh.figure)

    rebuild_ms = line("rebuild the whole widget instead", side_by_side({"r": rebuild}, 4)["r"][0])
    print(f"ratio full re-render / blitted PNG: {full_ms / blit_ms:5.1f}x;  rebuild / ε callback: "
          f"{rebuild_ms / med_eps:5.1f}x")
    for name, med in (("ε slider", med_eps), ("rounds slider", med_rounds), ("Next seed", med_next)):
        print(f"target median < 50 ms, {name}: {'met' if med < 50 else 'NOT met'} ({med:.1f} ms wall)")
    plt.close(box.figure)


def bench_measurement(repeats=3):
    print("Chapter 9 · the chapter's measurement")
    line("compare_learners(0.05): 8 learners x 1000 episodes x 800 steps",
         side_by_side({"c": lambda i: dagger.compare_learners(0.05)}, repeats)["c"][0])


if __name__ == "__main__":
    bench_dagger_widget()
    bench_measurement()

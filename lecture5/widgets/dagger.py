"""Chapter 9's simulation: the DAgger clone next to clean BC under the same kicks, and each learner's cost.

The builder returns an ``ipywidgets.VBox`` whose controls are attributes
(``epsilon_slider``, ``rounds_slider``, ``seed_box``, ``next_button``,
``expert_box``, ``status``, ``output``, ``image``, ``figure``), so a test can drive it
without a browser. Everything shown is computed by the library: DAgger by
:func:`lecture5.dagger.dagger` (trained once per ε, all rounds at once), the
episodes by :func:`lecture5.cliffwalk.run_episodes` (the kicks of Simulation 5), the
curves by :func:`lecture5.dagger.learner_costs`.

Training DAgger and measuring the learners at one ε takes about 0.1 s, more than the
kernel round trip of a key press. So each ε of the slider's grid is computed once and
kept (:class:`ByEpsilon`), and the values next to the current one (``WARM_STEPS`` grid
steps either side) are computed in a background thread while the student looks at the
figure: an arrow-key move of the ε slider then only redraws. A cached ε shows exactly
what a fresh computation at that ε shows.
"""

from __future__ import annotations

import threading

import ipywidgets as widgets
import numpy as np

from ..cliffwalk import make_world, run_episodes
from ..dagger import DAGGER_ROUNDS, dagger, learner_costs
from ..lane import HORIZON, LanePolicy
from ..plotting import style
from ..plotting.dagger import cost_artists, draw_cost_curves, draw_dagger_road, update_cost_curves, \
    update_dagger_road
from ._common import Simulation

__all__ = ["dagger_widget", "ByEpsilon", "MAX_ROUNDS", "WIDGET_HORIZONS", "WIDGET_EPISODES", "TRAIN_SEED",
           "EPSILON_MAX", "EPSILON_STEP", "WARM_STEPS"]

#: Largest number of DAgger rounds the rounds slider offers: the rounds chapter 9 measures.
MAX_ROUNDS = DAGGER_ROUNDS
#: Horizons and episodes of the widget's cost curves (fewer than the chapter's table, to stay fast).
WIDGET_HORIZONS = (25, 50, 100, 200, 400)
WIDGET_EPISODES = 100
#: Seed of DAgger's own rollouts, as in :func:`lecture5.dagger.compare_learners`.
TRAIN_SEED = 100
DPI = 80
#: Right end of the ε slider, and its step.
EPSILON_MAX = 0.2
EPSILON_STEP = 0.01
#: Grid values either side of the current ε that are computed ahead, in the background.
WARM_STEPS = 2


def _describe(name: str, ep) -> str:
    if ep.first_exit is None:
        return f"{name}: never left the band"
    where = f"{name}: left the band at step {ep.first_exit}"
    if ep.fell_off is not None:
        where += f", off the road at step {ep.fell_off}"
    return where + f" ({ep.fraction_outside:.0%} of steps outside)"


def _status(state, epsilon, seed, k) -> str:
    eps = state["episodes"]
    run, costs = state["run"], state["costs"]
    i = costs.index(HORIZON)
    p_bc, p_dg = costs.mean("clone", "off_road")[i], costs.mean(f"dagger {k}", "off_road")[i]
    who = "DAgger clone (= BC: no round yet)" if k == 0 else f"DAgger clone after {k} round{'s' if k > 1 else ''}"
    n_kicks = int((eps["clone"].kicks != 0).sum())
    return "<br>".join([
        f"seed {seed}, ε = {epsilon:.2f}: {n_kicks} kicks in {HORIZON} steps; DAgger's data: "
        f"{run.n_samples[k]:,} labelled states ({run.n_samples[0]:,} demonstrations + "
        f"{run.n_samples[k] - run.n_samples[0]:,} visited and labelled by the expert)",
        _describe("clean BC", eps["clone"]) + "; " + _describe(who, eps["dagger"]),
        f"over {costs.n_episodes} episodes of {HORIZON} steps: BC leaves the road in {p_bc:.0%} of them, "
        f"the DAgger clone in {p_dg:.0%}",
    ])


def _controls(epsilon, rounds, seed, show_expert) -> dict:
    return {
        "epsilon_slider": widgets.FloatSlider(value=epsilon, min=0.0, max=EPSILON_MAX, step=EPSILON_STEP,
                                              readout_format=".2f",
                                              description="per-step error ε", continuous_update=False,
                                              style={"description_width": "initial"}),
        "rounds_slider": widgets.IntSlider(value=rounds, min=0, max=MAX_ROUNDS, description="DAgger rounds",
                                           continuous_update=True, style={"description_width": "initial"}),
        "seed_box": widgets.IntText(value=seed, description="seed", layout=widgets.Layout(width="150px")),
        "next_button": widgets.Button(description="Next seed", icon="forward",
                                      tooltip="Add 1 to the seed: new kicks for the paths on the road"),
        "expert_box": widgets.Checkbox(value=show_expert, description="expert under the same kicks", indent=False),
    }


def _fixed_learners(world) -> dict:
    """The learners whose curves do not depend on ε's DAgger run: both BC clones and the expert."""
    return {"clone": world.policy("clone"), "recovery": world.policy("recovery"), "expert": LanePolicy.expert()}


def _key(epsilon: float) -> float:
    """An ε as the slider's grid holds it (0.07, not 0.07000000000000001)."""
    return round(float(epsilon), 6)


def _measure(world, eps: float) -> dict:
    """DAgger trained at ε (every round) and the fixed learners measured: one entry of :class:`ByEpsilon`.

    DAgger's rounds are measured when the rounds slider first reaches them, on the same kicks
    (``learner_costs`` with the same seed), into the entry's ``by_round``.
    """
    run = dagger(eps, MAX_ROUNDS, rng=np.random.default_rng(TRAIN_SEED), demos=world.demos)
    base = learner_costs(_fixed_learners(world), eps, WIDGET_HORIZONS, world.band, WIDGET_EPISODES, seed=0)
    return {"run": run, "epsilon": eps, "base": base, "by_round": {}}


class ByEpsilon:
    """DAgger's run and the fixed learners' costs at each ε, computed once per ε and kept.

    ``get(ε)`` returns the entry, computing it on first use; ``warm(ε)`` computes the grid
    values up to ``WARM_STEPS`` steps either side of ε in a background (daemon) thread, so
    that the next arrow-key move finds its entry ready. One lock: an ε is never computed
    twice, and a ``get`` of an ε the thread is computing waits for it.
    """

    def __init__(self, world):
        self.world = world
        self._entries: dict[float, dict] = {}
        self._lock = threading.Lock()
        self.thread: threading.Thread | None = None

    def __contains__(self, epsilon) -> bool:
        return _key(epsilon) in self._entries

    def get(self, epsilon) -> dict:
        key = _key(epsilon)
        with self._lock:
            if key not in self._entries:
                self._entries[key] = _measure(self.world, key)
            return self._entries[key]

    def costs(self, epsilon, k: int):
        """The fixed learners and DAgger round k at ε, on the same episodes (kept once measured)."""
        entry = self.get(epsilon)
        with self._lock:
            return _costs_with(entry, self.world, k)

    def neighbours(self, epsilon) -> list[float]:
        """The grid values within ``WARM_STEPS`` steps of ε, nearest first, inside the slider's range."""
        steps = [d for k in range(1, WARM_STEPS + 1) for d in (k, -k)]
        return [_key(epsilon + d * EPSILON_STEP) for d in steps
                if -1e-9 <= epsilon + d * EPSILON_STEP <= EPSILON_MAX + 1e-9]

    def warm(self, epsilon, k: int) -> threading.Thread | None:
        """Compute the neighbours of ε not kept yet, with DAgger round k's curve, in a background thread."""
        todo = [e for e in self.neighbours(epsilon) if e not in self]
        if not todo:
            return None
        self.thread = threading.Thread(target=lambda: [self.costs(e, k) for e in todo], daemon=True,
                                       name="lecture5-dagger-warm")
        self.thread.start()
        return self.thread


def _costs_with(state: dict, world, k: int):
    """The fixed learners and DAgger round k, on the same episodes (round 0 is the clean clone).

    ``state`` is an entry of :class:`ByEpsilon`; round k's curve is kept in its ``by_round``.
    """
    if k not in state["by_round"]:
        extra = learner_costs({f"dagger {k}": LanePolicy.linear(state["run"].weights[k])}, state["epsilon"],
                              WIDGET_HORIZONS, world.band, WIDGET_EPISODES, seed=0)
        state["by_round"][k] = state["base"].combined(extra)
    return state["by_round"][k]


def _figure(world, costs, rounds: int):
    """The road and the cost panel, drawn once; returns ``(fig, road, curves, moving)``."""
    fig, (road_ax, cost_ax) = style.new_figure(11.5, 4.6, ncols=2, gridspec_kw={"width_ratios": [1.45, 1.0]})
    road = draw_dagger_road(road_ax, world.band, float(HORIZON))
    curves = draw_cost_curves(cost_ax, costs, names=("clone", "recovery", "dagger", "expert"),
                              legend="below", labels={"dagger": "DAgger clone (rounds slider)"},
                              slots={"dagger": f"dagger {rounds}"})
    cost_ax.set_title("steps outside the band against H", fontsize=10)
    style.caption(fig, "Left: one episode, the same kicks for every driver. Right: mean ± 1 s.e. over "
                       f"{WIDGET_EPISODES} episodes, next to chapter 8's ε·H and ε·H² for this ε.")
    moving = [*road["paths"].values(), *road["dots"].values(), road["kicks"], road["title"], *cost_artists(curves)]
    return fig, road, curves, moving


def dagger_widget(epsilon: float = 0.05, rounds: int = 3, seed: int = 2, show_expert: bool = False, world=None,
                  warm: bool = True):
    """Build chapter 9's simulation and return it as a VBox (a :class:`~lecture5.widgets.Simulation`'s box).

    The ε slider shows DAgger trained at the new ε (all ``MAX_ROUNDS`` rounds) and every
    learner's cost re-measured, each computed once per ε (:class:`ByEpsilon`); the rounds
    slider picks which DAgger clone drives and which curve is shown; the seed draws new
    kicks for the paths. Every redraw is blitted.

    Parameters
    ----------
    epsilon : float in [0, EPSILON_MAX]
        Per-step kick probability, for DAgger's rollouts and for the episodes shown.
    rounds : int in [0, MAX_ROUNDS]
        DAgger rounds of the clone shown (0 is BC itself).
    seed : int
        Seed of the kicks of the paths (the same as Simulation 5's for one seed and ε).
    show_expert : bool
        Also drive the expert under the same kicks (a grey dashed path).
    world : lecture5.cliffwalk.CliffWalkWorld, optional
        Defaults to ``make_world(0)``.
    warm : bool
        Compute the ε values next to the current one ahead, in a background thread
        (``box.by_epsilon.thread``); without it each ε is computed on its first visit.
    """
    if not 0.0 <= epsilon <= EPSILON_MAX:
        raise ValueError(f"epsilon must be in [0, {EPSILON_MAX}] (the slider's range); got {epsilon!r}")
    if not 0 <= rounds <= MAX_ROUNDS:
        raise ValueError(f"rounds must be between 0 and {MAX_ROUNDS}; got {rounds!r}")
    world = make_world(0) if world is None else world
    by_epsilon = ByEpsilon(world)
    state = dict(by_epsilon.get(epsilon))
    fig, road, curves, moving = _figure(world, _costs_with(state, world, int(rounds)), int(rounds))
    sim = Simulation(fig, {"road": road, "curves": curves}, moving=moving, dpi=DPI)
    c = _controls(float(epsilon), int(rounds), int(seed), show_expert)
    sim.control(**c)
    status = widgets.HTML()

    def redraw():
        eps, k, s = state["epsilon"], int(c["rounds_slider"].value), int(c["seed_box"].value)
        drivers = {"clone": world.policy("clone"), "dagger": LanePolicy.linear(state["run"].weights[k], "dagger")}
        if c["expert_box"].value:
            drivers["expert"] = LanePolicy.expert()
        driven = run_episodes(drivers, eps, s, world.band)
        state["episodes"] = {**driven, "expert": driven.get("expert")}
        update_dagger_road(road, state["episodes"], title=f"seed {s} · ε = {eps:.2f} · DAgger rounds: {k}")
        state["costs"] = by_epsilon.costs(eps, k)
        update_cost_curves(curves, state["costs"], slots={"dagger": f"dagger {k}"})
        status.value = _status(state, eps, s, k)
        sim.refresh()

    def new_epsilon():
        eps = float(c["epsilon_slider"].value)
        state.update(by_epsilon.get(eps))
        redraw()
        if warm:
            by_epsilon.warm(eps, int(c["rounds_slider"].value))

    def next_seed():
        c["seed_box"].value = int(c["seed_box"].value) + 1   # its observer redraws

    sim.on(new_epsilon, c["epsilon_slider"])
    sim.on(redraw, c["rounds_slider"], c["seed_box"], c["expert_box"])
    sim.on(next_seed, c["next_button"])
    redraw()
    if warm:
        by_epsilon.warm(epsilon, int(rounds))
    rows = [widgets.HBox([c["epsilon_slider"], c["rounds_slider"]]),
            widgets.HBox([c["seed_box"], c["next_button"], c["expert_box"]])]
    return sim.box(rows, [status], status=status, world=world, state=state, redraw=redraw, by_epsilon=by_epsilon)


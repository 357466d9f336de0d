"""Simulation 5, the cliff walk: an ε slider, a seed box, Run, and a step slider that moves the dot.

The builder returns an ``ipywidgets.VBox`` whose controls are attributes
(``epsilon_slider``, ``seed_box``, ``run_button``, ``next_button``,
``step_slider``, ``play``, ``recovery_box``, ``expert_box``, ``status``,
``output``, ``image``, ``figure``), so a test can drive it without a browser.
The episodes come from :func:`lecture5.cliffwalk.run_episodes`: the clone's own
closed loop (all shown drivers in one batch, under the same kicks), never a scripted path.
"""

from __future__ import annotations

import ipywidgets as widgets

from ..cliffwalk import Episode, make_world, run_episode, run_episodes
from ..lane import HORIZON
from ..plotting import style
from ..plotting.cliffwalk import draw_cliff_walk, update_cliff_walk
from ._common import Simulation

__all__ = ["cliff_walk_widget", "episode_summary"]


def _describe(name: str, ep: Episode) -> str:
    if ep.first_exit is None:
        where = "never left the band"
    else:
        where = f"left the band at step {ep.first_exit}"
        if ep.fell_off is not None:
            where += f", off the road at step {ep.fell_off}"
    return f"{name}: {where}; {ep.fraction_outside:.0%} of steps outside the band"


def episode_summary(episodes: dict, epsilon: float, seed: int) -> str:
    """One line per shown policy, saying when it left the band and how long it stayed out."""
    names = {"clone": "clone (clean demos)", "recovery": "clone (with recoveries)", "expert": "expert"}
    first = next(ep for ep in episodes.values() if ep is not None)
    n_kicks = int((first.kicks != 0).sum())
    lines = [f"seed {seed}, ε = {epsilon:.2f}: {n_kicks} kicks in {first.kicks.size} steps"]
    lines += [_describe(names[k], ep) for k, ep in episodes.items() if ep is not None]
    return "<br>".join(lines)


def _road_figure(world, horizon):
    """The still road drawn once; returns ``(fig, artists, moving)``: each redraw moves paths, dots, kicks, title."""
    fig, ax = style.new_figure(8.5, 3.6)
    road_length = float(run_episode(world, 0.0, seed=0, horizon=horizon).distance[-1])
    artists = draw_cliff_walk(ax, world.band, road_length)
    style.caption(fig, "Green band: offsets seen in the demos. Beyond it the clone extrapolates, "
                       "and under-steers against the shoulder.")
    moving = [*artists["paths"].values(), *artists["dots"].values(), artists["kicks"], artists["title"]]
    return fig, artists, moving


def _controls(sim, epsilon, seed, horizon, show_recovery, show_expert) -> dict:
    """The ε slider, seed box, Run and Next buttons, step slider with its Play, and the two checkboxes."""
    step_slider = widgets.IntSlider(value=horizon, min=0, max=horizon, description="step t",
                                    continuous_update=True)
    # at the end, like step t; play restarts from 0
    play = widgets.Play(value=horizon, min=0, max=horizon, step=2, interval=40, description="play the episode")
    widgets.jslink((play, "value"), (step_slider, "value"))
    controls = {
        "epsilon_slider": widgets.FloatSlider(value=epsilon, min=0.0, max=0.3, step=0.01, readout_format=".2f",
                                              description="per-step error ε", continuous_update=True,
                                              style={"description_width": "initial"}),
        "seed_box": widgets.IntText(value=seed, description="seed", layout=widgets.Layout(width="150px")),
        "run_button": widgets.Button(description="Run", icon="play", button_style="primary",
                                     tooltip="Run one episode with this ε and this seed "
                                             "(same seed, same episode)"),
        "next_button": widgets.Button(description="Next seed", icon="forward",
                                      tooltip="Add 1 to the seed and run a fresh episode"),
        "step_slider": step_slider,
        "play": play,
        "recovery_box": widgets.Checkbox(value=show_recovery, description="clone trained with recoveries",
                                         indent=False),
        "expert_box": widgets.Checkbox(value=show_expert, description="expert under the same kicks",
                                       indent=False),
    }
    sim.control(**controls)
    return controls


def _layout(c):
    """The two rows of controls above the figure."""
    return [widgets.HBox([c["epsilon_slider"], c["seed_box"], c["run_button"], c["next_button"]]),
            widgets.HBox([c["play"], c["step_slider"], c["recovery_box"], c["expert_box"]])]


def cliff_walk_widget(epsilon: float = 0.05, seed: int = 2, show_recovery: bool = False,
                      show_expert: bool = True, world=None, horizon: int = HORIZON):
    """Build Simulation 5 and return it as a VBox (a :class:`~lecture5.widgets.Simulation`'s box).

    Run, Next seed, the ε slider and the checkboxes start a new episode; the
    step slider (and its Play) redraws only the paths, dots, kicks and title
    over the cached road (blitted).

    Parameters
    ----------
    epsilon : float
        Initial per-step error (probability of a steering kick).
    seed : int
        Initial seed of the kicks; the same seed and ε always give the same episode.
    show_recovery : bool
        Also drive the clone trained on demonstrations with recoveries.
    show_expert : bool
        Also drive the expert under the same kicks (a grey dashed path).
    world : lecture5.cliffwalk.CliffWalkWorld, optional
        Defaults to ``make_world(0)``.
    """
    world = make_world(0) if world is None else world
    fig, artists, moving = _road_figure(world, horizon)
    sim = Simulation(fig, artists, moving=moving)
    c = _controls(sim, epsilon, seed, horizon, show_recovery, show_expert)
    status = widgets.HTML()
    state = {"episodes": {}, "epsilon": epsilon, "seed": seed}

    def redraw():
        t = c["step_slider"].value
        update_cliff_walk(artists, state["episodes"], upto=t,
                          title=f"seed {state['seed']} · ε = {state['epsilon']:.2f} · step {t} of {horizon}")
        sim.refresh()

    def new_episode():
        eps, s = float(c["epsilon_slider"].value), int(c["seed_box"].value)
        shown = {"clone": True, "recovery": c["recovery_box"].value, "expert": c["expert_box"].value}
        driven = run_episodes({name: world.policy(name) for name, on in shown.items() if on}, eps, s, world.band,
                              horizon)
        state["episodes"] = {name: driven.get(name) for name in shown}
        state["epsilon"], state["seed"] = eps, s
        status.value = episode_summary(state["episodes"], eps, s)
        if c["step_slider"].value != horizon:
            c["step_slider"].value = horizon  # its observer redraws
        else:
            redraw()

    def next_seed():
        c["seed_box"].value = int(c["seed_box"].value) + 1
        new_episode()

    sim.on(new_episode, c["run_button"], c["epsilon_slider"], c["recovery_box"], c["expert_box"])
    sim.on(next_seed, c["next_button"])
    sim.on(redraw, c["step_slider"])
    new_episode()
    return sim.box(_layout(c), [status], status=status, world=world,
                   episodes=lambda: dict(state["episodes"]))

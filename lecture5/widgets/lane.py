"""Simulation 5, the cliff walk: an ε slider, a seed box, Run, and a step slider that moves the dot.

The builder returns an ``ipywidgets.VBox`` whose controls are attributes
(``epsilon_slider``, ``seed_box``, ``run_button``, ``next_button``,
``step_slider``, ``play``, ``recovery_box``, ``expert_box``, ``status``,
``output``, ``image``, ``figure``), so a test can drive it without a browser.
The episodes come from :func:`lecture5.lane.run_episode`: the clone's own
closed loop, never a scripted path.
"""

from __future__ import annotations

from ..lane import HORIZON, Episode, make_world, run_episode
from ._blit import blit_refresh
from ._common import figure_image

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
    """The still road drawn once, and an image whose refresh redraws only the paths, dots, kicks, title."""
    from ..plotting import style
    from ..plotting.lane import draw_cliff_walk

    fig, ax = style.new_figure(8.5, 3.6)
    road_length = float(run_episode(world, 0.0, seed=0, horizon=horizon).distance[-1])
    artists = draw_cliff_walk(ax, world.band, road_length)
    style.caption(fig, "Green band: offsets seen in the demos. Beyond it the clone extrapolates, "
                       "and under-steers against the shoulder.")
    image = figure_image(fig)
    dynamic = [*artists["paths"].values(), *artists["dots"].values(), artists["kicks"], artists["title"]]
    # the still road is rendered once; each refresh redraws the paths, dots, kicks and title over it
    image.refresh = blit_refresh(fig, image, dynamic, dpi=90, freeze_layout=True)
    image.refresh_all = image.refresh.refresh_all   # after a change to a still artist
    return fig, artists, image


def _controls(widgets, epsilon, seed, horizon, show_recovery, show_expert) -> dict:
    """The ε slider, seed box, Run and Next buttons, step slider with its Play, and the two checkboxes."""
    epsilon_slider = widgets.FloatSlider(value=epsilon, min=0.0, max=0.3, step=0.01, readout_format=".2f",
                                         description="per-step error ε", continuous_update=True,
                                         style={"description_width": "initial"})
    seed_box = widgets.IntText(value=seed, description="seed", layout=widgets.Layout(width="150px"))
    run_button = widgets.Button(description="Run", icon="play", button_style="primary",
                                tooltip="Run one episode with this ε and this seed (same seed, same episode)")
    next_button = widgets.Button(description="Next seed", icon="forward",
                                 tooltip="Add 1 to the seed and run a fresh episode")
    step_slider = widgets.IntSlider(value=horizon, min=0, max=horizon, description="step t",
                                    continuous_update=True)
    play = widgets.Play(value=horizon, min=0, max=horizon, step=2, interval=40, description="play the episode")  # at the end, like step t; play restarts from 0
    widgets.jslink((play, "value"), (step_slider, "value"))
    recovery_box = widgets.Checkbox(value=show_recovery, description="clone trained with recoveries",
                                    indent=False)
    expert_box = widgets.Checkbox(value=show_expert, description="expert under the same kicks", indent=False)
    return {"epsilon": epsilon_slider, "seed": seed_box, "run": run_button, "next": next_button,
            "step": step_slider, "play": play, "recovery": recovery_box, "expert": expert_box}


def _guard(output):
    """Wrap callbacks so that their errors are shown in ``output`` (and cleared once they run clean)."""
    def guarded(fn):
        def callback(*_):
            try:
                fn()
            except Exception as exc:  # shown to the student, not swallowed
                output.outputs = ()
                output.append_stdout(f"{type(exc).__name__}: {exc}\n")
            else:
                if output.outputs:
                    output.outputs = ()
        return callback
    return guarded


def _wire(c, guarded, new_episode, redraw):
    """Run and the ε slider and checkboxes start a new episode; Next seed adds 1 first; step t redraws."""
    def on_next():
        c["seed"].value = int(c["seed"].value) + 1
        new_episode()

    c["run"].on_click(guarded(new_episode))
    c["next"].on_click(guarded(on_next))
    for name in ("epsilon", "recovery", "expert"):
        c[name].observe(guarded(new_episode), names="value")
    c["step"].observe(guarded(redraw), names="value")


def _assemble(widgets, c, image, status, output):
    """The VBox of the simulation, with its controls as attributes."""
    controls = widgets.HBox([c["epsilon"], c["seed"], c["run"], c["next"]])
    timeline = widgets.HBox([c["play"], c["step"], c["recovery"], c["expert"]])
    box = widgets.VBox([controls, timeline, image, status, output])
    box.epsilon_slider, box.seed_box, box.run_button, box.next_button = c["epsilon"], c["seed"], c["run"], c["next"]
    box.step_slider, box.play, box.recovery_box, box.expert_box = c["step"], c["play"], c["recovery"], c["expert"]
    box.status, box.output, box.image = status, output, image
    return box


def cliff_walk_widget(epsilon: float = 0.05, seed: int = 2, show_recovery: bool = False,
                      show_expert: bool = True, world=None, horizon: int = HORIZON):
    """Build Simulation 5 and return it as a VBox.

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
    world : lecture5.lane.CliffWalkWorld, optional
        Defaults to ``make_world(0)``.
    """
    import ipywidgets as widgets

    from ..plotting.lane import update_cliff_walk

    world = make_world(0) if world is None else world
    fig, artists, image = _road_figure(world, horizon)
    c = _controls(widgets, epsilon, seed, horizon, show_recovery, show_expert)
    epsilon_slider, seed_box, step_slider = c["epsilon"], c["seed"], c["step"]
    status = widgets.HTML()
    output = widgets.Output()
    state = {"episodes": {}, "epsilon": epsilon, "seed": seed}

    def redraw():
        t = step_slider.value
        update_cliff_walk(artists, state["episodes"], upto=t,
                          title=f"seed {state['seed']} · ε = {state['epsilon']:.2f} · step {t} of {horizon}")
        image.refresh()

    def new_episode():
        eps, s = float(epsilon_slider.value), int(seed_box.value)
        shown = {"clone": True, "recovery": c["recovery"].value, "expert": c["expert"].value}
        state["episodes"] = {name: run_episode(world, eps, seed=s, policy=name, horizon=horizon) if on else None
                             for name, on in shown.items()}
        state["epsilon"], state["seed"] = eps, s
        status.value = episode_summary(state["episodes"], eps, s)
        if step_slider.value != horizon:
            step_slider.value = horizon  # its observer redraws
        else:
            redraw()

    _wire(c, _guard(output), new_episode, redraw)
    new_episode()

    box = _assemble(widgets, c, image, status, output)
    box.figure, box.artists = fig, artists
    box.world = world
    box.episodes = lambda: dict(state["episodes"])
    return box

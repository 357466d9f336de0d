"""Widgets and figures of chapters 0-2, driven from Python: set sliders, click buttons,
and check that the figure's artists (not just the widget values) follow."""

from __future__ import annotations

import io

import numpy as np
import pytest

import lecture5 as l5
from lecture5 import hallway
from lecture5.plotting import mdp as loop_plot
from lecture5.plotting import returns as returns_plot
from lecture5.plotting import style
from lecture5.plotting.style import COLORS
from lecture5.widgets import show
from lecture5.widgets.returns import hallway_widget
from lecture5.widgets.mdp import EXPLANATIONS, mdp_loop_widget


def _heights(bars):
    return [b.get_height() for b in bars if b.get_visible()]


@pytest.fixture(scope="module")
def hall():
    return hallway_widget(gamma=0.5, start=0)


def test_hallway_gamma_slider_feeds_bars_marker_and_verdict(hall):
    hall.gamma_slider.value = 0.3
    before_png = hall.image.value
    bars = hall.artists["bars"]
    assert hall.comparison.gamma == pytest.approx(0.3)
    assert _heights(bars["weighted"]) == pytest.approx((0.3 ** np.arange(5) * l5.returns.trip_rewards(0)).tolist())
    assert hall.comparison.verdict == "stay"
    assert "Staying put wins" in hall.verdict.value
    assert "staying put wins" in hall.artists["hallway"]["verdict"].get_text()

    hall.gamma_slider.value = 0.95
    assert _heights(bars["weighted"]) == pytest.approx((0.95 ** np.arange(5) * l5.returns.trip_rewards(0)).tolist())
    assert _heights(bars["raw"]) == pytest.approx(l5.returns.trip_rewards(0).tolist())
    x, y = hall.artists["curve"]["marker"].get_data()
    assert x[0] == pytest.approx(0.95) and y[0] == pytest.approx(l5.returns.go_return(0.95, 0))
    assert hall.comparison.verdict == "go" and "The trip pays" in hall.verdict.value
    assert f"{l5.returns.go_return(0.95, 0):+.3f}" in bars["total"].get_text()
    assert hall.image.value != before_png, "the picture did not change with γ"


def test_hallway_start_slider_changes_trip_length_and_curve(hall):
    hall.gamma_slider.value = 0.5
    hall.start_slider.value = 3
    bars = hall.artists["bars"]
    assert len(_heights(bars["weighted"])) == 2
    assert not any(b.get_visible() for b in bars["weighted"][2:])
    xs, ys = hall.artists["curve"]["go_line"].get_data()
    assert np.asarray(ys) == pytest.approx(l5.returns.go_return_curve(np.asarray(xs), start=3))
    robot_x, _ = hall.artists["hallway"]["robot"].get_data()
    assert robot_x[0] == pytest.approx(3.47)
    assert "tile 3" in hall.artists["curve"]["title"].get_text()
    assert hall.comparison.verdict == "go"  # from tile 3 a γ of 0.5 already pays
    hall.start_slider.value = 0


def test_hallway_controls_are_labelled(hall):
    assert "γ" in hall.gamma_slider.description and hall.gamma_slider.readout
    assert hall.start_slider.description == "start tile"
    assert (hall.start_slider.min, hall.start_slider.max) == (0, 4)


def test_blitted_frame_matches_a_full_render():
    """The fast redraw must show the same picture as drawing the figure from scratch."""
    from PIL import Image

    w = hallway_widget(gamma=0.2)
    w.gamma_slider.value = 0.8
    w.start_slider.value = 1
    fast = np.asarray(Image.open(io.BytesIO(w.image.value)).convert("RGB"), dtype=float)
    gammas = np.linspace(0, 1, 201)
    fig, _ = returns_plot.hallway_figure(l5.returns.compare_trip(0.8, 1), gammas, l5.returns.go_return_curve(gammas, 1))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=80)
    full = np.asarray(Image.open(buf).convert("RGB"), dtype=float)
    assert fast.shape == full.shape
    assert np.abs(fast - full).mean() < 2.0, "the blitted frame differs from a full render"


def test_mdp_loop_buttons_highlight_in_place_and_explain():
    w = mdp_loop_widget()
    boxes, arrows = w.artists["boxes"], w.artists["arrows"]
    idle = boxes["State"].get_facecolor()
    first_png = w.image.value
    for name in ["State", "Policy", "Action", "Reward", "Transition"]:
        w.buttons[name].click()
        assert w.selected == name
        assert w.explanation.value == EXPLANATIONS[name]
        assert boxes[name].get_linewidth() == 3.0
        assert boxes[name].get_facecolor() != idle
        others = [p for p in boxes if p != name]
        assert all(boxes[p].get_facecolor() == idle and boxes[p].get_linewidth() < 3 for p in others)
        into = [k for k in arrows if k[1] == name]
        assert into and all(arrows[k].get_linewidth() > 2 for k in into)
        assert all(arrows[k].get_linewidth() < 2 for k in arrows if k[1] != name)
        assert w.buttons[name].button_style == "warning"
    assert w.image.value != first_png
    assert all(button.tooltip for button in w.buttons.values())


def test_transition_arrow_closes_the_ring():
    fig, ax = style.new_figure()
    art = loop_plot.draw_mdp_loop(ax)
    assert ("Transition", "State") in art["arrows"] and ("Action", "Reward") in art["arrows"]
    assert not any(src == "Reward" for src, _ in art["arrows"]), "the reward must not feed the loop"
    with pytest.raises(ValueError, match="one of"):
        loop_plot.highlight_piece(art, "Value")
    loop_plot.highlight_piece(art, "Policy")
    loop_plot.highlight_piece(art, None)
    assert all(b.get_linewidth() < 3 for b in art["boxes"].values())


def test_trajectory_figure_draws_every_state():
    mdp = hallway()
    pi = l5.mdp.lean_toward_dock(mdp)
    runs = l5.returns.sample_rollouts(mdp, pi, 3, 12, seeds=range(4))
    fig, ax = style.new_figure()
    lines = returns_plot.draw_trajectories(ax, runs, mdp.n_states, labels=list("abcd"), horizon=12)
    assert len(lines) == 4
    for line, run in zip(lines, runs):
        assert np.asarray(line.get_xdata()).tolist() == list(range(run.states.size))
        assert np.round(line.get_ydata()).tolist() == run.states.tolist()
    assert len({line.get_color() for line in lines}) == 4
    assert ax.get_xlabel() and ax.get_ylabel()


def test_figures_use_the_palette_and_label_axes():
    gammas = np.linspace(0, 1, 11)
    fig, art = returns_plot.hallway_figure(l5.returns.compare_trip(0.5), gammas, l5.returns.go_return_curve(gammas))
    palette = {c.lower() for c in COLORS.values()}
    assert art["curve"]["go_line"].get_color().lower() in palette
    labelled = [ax for ax in fig.axes if ax.axison]
    assert len(labelled) == 2 and all(ax.get_xlabel() and ax.get_ylabel() for ax in labelled)
    assert fig.texts and fig.texts[-1].get_text(), "no caption"


def test_widgets_do_nothing_while_autograding(monkeypatch):
    built = []
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    assert show(lambda: built.append(1)) is None
    assert not built


def test_fast_png_encoder_is_lossless():
    from PIL import Image

    from lecture5.widgets._blit import encode_png

    rgb = np.random.default_rng(0).integers(0, 256, size=(7, 5, 3), dtype=np.uint8)
    back = np.asarray(Image.open(io.BytesIO(encode_png(rgb))).convert("RGB"))
    assert back.shape == rgb.shape and np.array_equal(back, rgb)


def _builders():
    from lecture5.widgets.compounding import cliff_cost_widget
    from lecture5.widgets.evaluation import backup_stepper_widget, value_heatmap_widget
    from lecture5.widgets.cliffwalk import cliff_walk_widget

    return [hallway_widget, mdp_loop_widget, value_heatmap_widget, backup_stepper_widget,
            cliff_walk_widget, cliff_cost_widget]


@pytest.mark.parametrize("builder", _builders(), ids=lambda b: b.__name__)
def test_every_simulation_follows_the_one_protocol(builder):
    """One figure, one image, one error output, named controls: every builder goes through Simulation."""
    import matplotlib.pyplot as plt

    from lecture5.widgets import Simulation

    box = builder()
    sim = box.simulation
    assert isinstance(sim, Simulation)
    assert box.image is sim.image and box.figure is sim.figure is box.image.figure
    assert box.output is sim.output and box.children[-1] is box.output
    assert box.image in box.children and box.image.value[:8] == b"\x89PNG\r\n\x1a\n"
    for name, control in sim.controls.items():
        assert getattr(box, name) is control
        assert name.endswith(("_slider", "_button", "_menu", "_dropdown", "_box")) or name == "play", name
    assert not box.output.outputs
    plt.close(box.figure)


def test_hallway_callback_errors_go_to_the_output(monkeypatch):
    box = hallway_widget(gamma=0.5)
    monkeypatch.setattr(l5.returns, "compare_trip", lambda *a: 1 / 0)
    box.gamma_slider.value = 0.7
    assert "ZeroDivisionError" in "".join(o.get("text", "") for o in box.output.outputs)
    monkeypatch.undo()
    box.gamma_slider.value = 0.8          # the next clean run clears the message
    assert not box.output.outputs


def test_start_tile_redraws_in_place_without_a_full_render(monkeypatch):
    """The start-tile slider blits (robot, arrow, curve into the cached background): no canvas.draw."""
    box = hallway_widget(gamma=0.5)
    draws = []
    canvas = box.figure.canvas
    monkeypatch.setattr(canvas, "draw", lambda *a, **k: draws.append(1))
    png = box.image.value
    box.start_slider.value = 2
    assert not draws and box.image.value != png and not box.output.outputs


def test_hallway_at_two_decimals_never_writes_chapter_3s_answer():
    """Chapter 0 shows its scores to 2 decimals: from tile 1 at γ = 0.9 the trip is worth
    G = 0.458 (Exercise 3.1's hand answer); the simulation shows 0.46 and not the answer."""
    box = hallway_widget(gamma=0.5, start=0, decimals=2)
    box.start_slider.value = 1
    box.gamma_slider.value = 0.9
    answer = l5.returns.go_return(0.9, 1)
    assert f"{answer:.3f}" == "0.458"
    texts = [box.verdict.value, box.artists["bars"]["total"].get_text(),
             box.artists["hallway"]["verdict"].get_text()]
    assert all("0.458" not in t for t in texts), texts
    assert any(f"{answer:+.2f}" in t for t in texts), texts
    assert f"{answer:+.3f}" in hallway_widget(gamma=0.9, start=1).artists["bars"]["total"].get_text()

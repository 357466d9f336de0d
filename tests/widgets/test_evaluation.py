"""Simulations 3 and 4 (chapters 4 and 5) and the chapter 3 figure, driven from Python.

Each test sets a slider or clicks a button and reads the figure's artists back:
the heat-strip array and its printed numbers, bar heights, the sweep counter.
"""

from __future__ import annotations

import numpy as np
import pytest

import lecture5 as l5
from lecture5.plotting import style
from lecture5.plotting.evaluation import draw_backup_bars, draw_value_tiles, update_backup_bars, update_value_tiles
from lecture5.plotting.returns import draw_partial_sums
from lecture5.widgets.evaluation import backup_stepper_widget, value_heatmap_widget


def _strip(box):
    return np.asarray(box.artists["V"]["image"].get_array(), dtype=float)[0]


def _tile_texts(box):
    return [t.get_text() for t in box.artists["V"]["texts"][0]]


def _bar_heights(box):
    return np.array([bar.get_height() for bar in box.artists["bars"]])


# --------------------------------------------------------------------------- Simulation 3

def test_value_heatmap_starts_at_the_exact_values():
    box = value_heatmap_widget(n_tiles=6, gamma=0.9)
    mdp = l5.hallway(6)
    exact = l5.evaluate_exact(mdp, l5.toward_dock(mdp), 0.9)
    np.testing.assert_allclose(_strip(box), exact)
    assert _tile_texts(box) == [f"{v:.3f}" for v in exact]
    assert box.gamma_slider.value == pytest.approx(0.9)
    assert box.gamma_slider.description and box.gamma_slider.readout


def test_moving_the_gamma_slider_updates_strip_numbers_and_q_grid_in_place():
    box = value_heatmap_widget(n_tiles=6, gamma=0.9)
    image_artist = box.artists["V"]["image"]
    q_artist = box.artists["Q"]["image"]
    n_images = len(box.figure.axes[0].images)
    png_before = box.image.value
    box.gamma_slider.value = 0.3
    mdp = l5.hallway(6)
    V = l5.evaluate_exact(mdp, l5.toward_dock(mdp), 0.3)
    np.testing.assert_allclose(_strip(box), V)
    assert _tile_texts(box) == [f"{v:.3f}" for v in V]
    np.testing.assert_allclose(np.asarray(q_artist.get_array()), l5.q_values(mdp, V, 0.3).T)
    # the same artists were updated, nothing was added, and the picture was re-rendered
    assert box.artists["V"]["image"] is image_artist
    assert len(box.figure.axes[0].images) == n_images
    assert box.image.value != png_before
    assert not box.output.outputs, "the callback raised"


def test_values_rise_toward_the_dock_and_the_far_tile_flips_sign():
    box = value_heatmap_widget()
    strips = {}
    for gamma in (0.2, 0.5, 0.8, 0.99):
        box.gamma_slider.value = gamma
        strips[gamma] = _strip(box)
        assert np.all(np.diff(strips[gamma][:5]) > 0), f"values must climb toward the dock at γ={gamma}"
        assert strips[gamma][-1] == 0.0  # the dock stays at 0
    assert strips[0.2][0] < 0.0 < strips[0.99][0]


def test_value_heatmap_accepts_gamma_one_and_zero():
    box = value_heatmap_widget()
    box.gamma_slider.value = 1.0
    np.testing.assert_allclose(_strip(box), [0.6, 0.7, 0.8, 0.9, 1.0, 0.0])
    box.gamma_slider.value = 0.0
    np.testing.assert_allclose(_strip(box), [-0.1, -0.1, -0.1, -0.1, 1.0, 0.0])
    assert not box.output.outputs


def test_text_colour_follows_the_tile_brightness():
    fig, ax = style.new_figure()
    artists = draw_value_tiles(ax, [-0.5, 1.0], ["tile 0", "DOCK"], vmin=-0.5, vmax=1.0)
    colours = [t.get_color() for t in artists["texts"][0]]
    assert colours == ["white", "black"]
    update_value_tiles(artists, [1.0, -0.5])
    assert [t.get_color() for t in artists["texts"][0]] == ["black", "white"]


# --------------------------------------------------------------------------- Simulation 4

def test_backup_stepper_starts_at_zero_with_labelled_buttons():
    box = backup_stepper_widget(n_tiles=10, gamma=0.9)
    assert np.all(_bar_heights(box) == 0.0)
    assert box.artists["counter"].get_text() == "sweep 0"
    for button in (box.backup_button, box.reset_button):
        assert button.description and button.tooltip


def test_each_backup_moves_the_dock_reward_one_tile_left():
    box = backup_stepper_widget(n_tiles=10, gamma=0.9)
    exact = box.stepper.exact
    for k in range(1, 10):
        box.backup_button.click()
        heights = _bar_heights(box)
        assert box.artists["counter"].get_text().startswith(f"sweep {k} ")
        assert box.status.value.startswith(f"sweep {k} ")
        positive = np.flatnonzero(heights > 0)
        # after k sweeps exactly the k tiles nearest the dock know about the reward
        # (those far enough that 0.9^j outweighs the costs; at γ = 0.9 and 10 tiles that is all of them
        # up to tile 3, whose final value is still positive)
        assert positive.tolist() == [t for t in range(9 - k, 9) if exact[t] > 0]
        np.testing.assert_allclose(heights[9 - k:], exact[9 - k:])
        assert [lab.get_text() for lab in box.artists["labels"]] == [f"{h:.2f}" for h in heights]
    np.testing.assert_allclose(_bar_heights(box), exact)
    assert not box.output.outputs


def test_bars_match_the_library_history_and_turn_dark_when_settled():
    box = backup_stepper_widget(n_tiles=10, gamma=0.9)
    mdp = l5.hallway(10)
    history = l5.evaluation_sweeps(mdp, l5.toward_dock(mdp), 0.9, n_sweeps=4)
    colours = []
    for k in range(1, 5):
        box.backup_button.click()
        np.testing.assert_allclose(_bar_heights(box), history[k])
        colours.append([tuple(b.get_facecolor()) for b in box.artists["bars"]])
    # tile 8 (next to the dock) settles after one sweep, tile 5 only after four
    assert colours[0][8] == colours[3][5] != colours[0][5]


def test_reset_returns_to_zeros_and_sweep_zero():
    box = backup_stepper_widget(n_tiles=10, gamma=0.9)
    for _ in range(3):
        box.backup_button.click()
    assert np.any(_bar_heights(box) != 0.0)
    png = box.image.value
    box.reset_button.click()
    assert np.all(_bar_heights(box) == 0.0)
    assert box.artists["counter"].get_text() == "sweep 0"
    assert box.stepper.sweeps == 0
    assert box.image.value != png
    box.backup_button.click()
    np.testing.assert_allclose(_bar_heights(box), l5.bellman_backup(
        box.stepper.mdp, box.stepper.policy, np.zeros(10), 0.9))


def test_stepper_with_a_stochastic_policy_converges_to_its_fixed_point():
    mdp = l5.hallway(6)
    policy = l5.mdp.lean_toward_dock(mdp, 0.8)
    box = backup_stepper_widget(n_tiles=6, gamma=0.9, policy=policy)
    errors = []
    for _ in range(40):
        box.backup_button.click()
        errors.append(box.stepper.max_error)
    assert errors[-1] < 1e-2 < errors[0]
    assert all(b <= a + 1e-12 for a, b in zip(errors, errors[1:]))


def test_update_backup_bars_moves_labels_below_negative_bars():
    fig, ax = style.new_figure()
    artists = draw_backup_bars(ax, np.zeros(3), ["A", "B", "DOCK"], exact=[0.8, 1.0, 0.0])
    update_backup_bars(artists, [-0.1, 1.0, 0.0], sweeps=1, change=[0.1, 1.0, 0.0])
    a, b, _ = artists["labels"]
    assert a.get_text() == "-0.10" and a.get_position()[1] < -0.1 and a.get_va() == "top"
    assert b.get_position()[1] > 1.0 and b.get_va() == "bottom"
    assert artists["counter"].get_text() == "sweep 1 · largest change 1"


# --------------------------------------------------------------------------- chapter 3 figure

def test_partial_sums_figure_draws_bounds_only_for_gamma_below_one():
    fig, ax = style.new_figure()
    gammas = (0.5, 0.9, 1.0)
    artists = draw_partial_sums(ax, {g: l5.returns.partial_sums(1.0, g, 30) for g in gammas},
                                {g: l5.return_bound(1.0, g) for g in gammas})
    assert set(artists["bounds"]) == {0.5, 0.9}
    assert artists["bounds"][0.9].get_ydata()[0] == pytest.approx(10.0)
    y = artists["lines"][0.9].get_ydata()
    assert np.all(np.diff(y) > 0) and y[-1] < 10.0
    np.testing.assert_allclose(artists["lines"][1.0].get_ydata(), np.arange(1, 31))
    assert ax.get_xlabel() and ax.get_ylabel()


def test_widgets_are_skipped_while_autograding(monkeypatch):
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    assert l5.widgets.show(backup_stepper_widget) is None
    assert l5.widgets.show(value_heatmap_widget) is None


def test_policy_menu_of_the_heatmap_switches_to_the_stochastic_policy():
    box = value_heatmap_widget(gamma=0.9)
    assert list(box.policy_menu.options) == ["always toward the dock", "right 80% / left 20%"]
    deterministic = _strip(box)
    box.policy_menu.value = "right 80% / left 20%"
    mdp = l5.hallway(6)
    lean = l5.mdp.lean_toward_dock(mdp, 0.8)
    np.testing.assert_allclose(_strip(box), l5.evaluate_exact(mdp, lean, 0.9))
    assert np.all(_strip(box)[:5] < deterministic[:5])  # stepping back costs value
    box.gamma_slider.value = 0.5  # the slider now moves the stochastic policy's values
    np.testing.assert_allclose(_strip(box), l5.evaluate_exact(mdp, lean, 0.5))
    np.testing.assert_array_equal(box.policy, lean)
    assert not box.output.outputs


def test_policy_menu_of_the_stepper_starts_over_with_new_fixed_point_ticks():
    box = backup_stepper_widget(n_tiles=10, gamma=0.9)
    for _ in range(4):
        box.backup_button.click()
    box.policy_menu.value = "right 80% / left 20%"
    mdp = l5.hallway(10)
    lean = l5.mdp.lean_toward_dock(mdp, 0.8)
    assert np.all(_bar_heights(box) == 0.0) and box.stepper.sweeps == 0
    assert box.artists["counter"].get_text() == "sweep 0"
    np.testing.assert_allclose(box.artists["targets"].get_ydata(), l5.evaluate_exact(mdp, lean, 0.9))
    box.backup_button.click()
    box.backup_button.click()
    np.testing.assert_allclose(_bar_heights(box), l5.evaluation_sweeps(mdp, lean, 0.9, n_sweeps=2)[2])
    assert not box.output.outputs

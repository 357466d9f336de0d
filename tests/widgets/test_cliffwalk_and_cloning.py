"""Plotting and widget layers of chapters 6 and 7: drive Simulation 5 from Python, read its artists."""

import numpy as np
import pytest

import lecture5 as l5
from lecture5.plotting import style
from lecture5.plotting.cloning import draw_clone_vs_expert, draw_demo_states, draw_policy_slice, update_clone_vs_expert
from lecture5.plotting.cliffwalk import PATH_STYLES, draw_cliff_walk, draw_recovery_comparison, update_cliff_walk
from lecture5.widgets.cliffwalk import cliff_walk_widget


@pytest.fixture(scope="module")
def world():
    return l5.cliffwalk.make_world(0)


@pytest.fixture()
def box(world):
    return cliff_walk_widget(epsilon=0.05, seed=2, world=world)


def _path(box, name="clone"):
    x, y = box.artists["paths"][name].get_data()
    return np.asarray(x, dtype=float), np.asarray(y, dtype=float)


# --- Simulation 5 -----------------------------------------------------------------------------

def test_widget_exposes_its_controls(box):
    for name in ("epsilon_slider", "seed_box", "run_button", "next_button", "step_slider", "play",
                 "recovery_box", "expert_box", "status", "output", "image", "figure"):
        assert hasattr(box, name), name
    assert box.epsilon_slider.description and box.run_button.tooltip and box.next_button.tooltip
    assert box.image.value[:8] == b"\x89PNG\r\n\x1a\n"


def test_first_path_is_the_clones_own_rollout(box, world):
    x, y = _path(box)
    ep = l5.cliffwalk.run_episode(world, 0.05, seed=2)
    np.testing.assert_allclose(y, np.clip(ep.offsets, -3, 3))
    np.testing.assert_allclose(x, ep.distance)
    assert "seed 2" in box.status.value and "off the road at step" in box.status.value


def test_run_with_new_epsilon_and_seed_changes_the_path(box, world):
    before = _path(box)[1].copy()
    png = box.image.value
    box.epsilon_slider.value = 0.2   # reruns at the same seed
    box.seed_box.value = 13
    box.run_button.click()
    after = _path(box)[1]
    assert not np.array_equal(before, after)
    assert box.image.value != png
    np.testing.assert_allclose(after, np.clip(l5.cliffwalk.run_episode(world, 0.2, seed=13).offsets, -3, 3))
    assert not box.output.outputs


def test_same_seed_same_episode(box):
    box.seed_box.value = 5
    box.run_button.click()
    first = _path(box)[1].copy()
    box.next_button.click()
    assert box.seed_box.value == 6
    assert not np.array_equal(first, _path(box)[1])
    box.seed_box.value = 5
    box.run_button.click()
    np.testing.assert_array_equal(first, _path(box)[1])


def test_step_slider_moves_the_dot_along_the_path(box):
    x, y = _path(box)
    box.step_slider.value = 40
    dx, dy = box.artists["dots"]["clone"].get_data()
    assert dx[0] == x[40] and dy[0] == y[40]
    assert len(_path(box)[0]) == 41
    assert "step 40" in box.artists["title"].get_text()


def test_recovery_and_expert_paths_toggle(box, world):
    assert len(_path(box, "recovery")[0]) == 0
    box.recovery_box.value = True
    np.testing.assert_allclose(_path(box, "recovery")[1],
                               np.clip(l5.cliffwalk.run_episode(world, 0.05, seed=2, policy="recovery").offsets, -3, 3))
    box.expert_box.value = False
    assert len(_path(box, "expert")[0]) == 0


def test_clone_drifts_off_band_more_at_high_epsilon_in_the_widget(box):
    def fraction_out(eps):
        box.epsilon_slider.value = eps
        outs = []
        for seed in range(15):
            box.seed_box.value = seed
            box.run_button.click()
            outs.append(box.episodes()["clone"].fraction_outside)
        return np.mean(outs)
    assert fraction_out(0.2) > fraction_out(0.02) + 0.3


def test_callback_errors_are_shown_in_the_output(box, monkeypatch):
    import lecture5.widgets.cliffwalk as module

    def broken(*args, **kwargs):
        raise RuntimeError("simulated failure")

    monkeypatch.setattr(module, "run_episodes", broken)
    box.run_button.click()
    text = "".join(o.get("text", "") for o in box.output.outputs)
    assert "simulated failure" in text


def test_show_skips_the_widget_while_autograding(monkeypatch):
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    assert l5.widgets.show(cliff_walk_widget) is None


# --- static figures ---------------------------------------------------------------------------

def test_cliff_walk_figure_labels_and_update(world):
    fig, ax = style.new_figure(8.5, 3.6)
    artists = draw_cliff_walk(ax, world.band, 200.0, policies=("clone", "expert"))
    assert "(m)" in ax.get_xlabel() and "(m)" in ax.get_ylabel()
    assert set(artists["paths"]) == {"clone", "expert"}
    ep = l5.cliffwalk.run_episode(world, 0.1, seed=1)
    update_cliff_walk(artists, {"clone": ep, "expert": None}, upto=10, title="t")
    assert len(artists["paths"]["clone"].get_xdata()) == 11 and len(artists["paths"]["expert"].get_xdata()) == 0
    kick_x = artists["kicks"].get_xdata()
    np.testing.assert_allclose(kick_x, ep.distance[np.flatnonzero(ep.kicks[:10])])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert PATH_STYLES["clone"]["label"] in labels and PATH_STYLES["recovery"]["label"] not in labels


def test_clone_vs_expert_points_and_placeholder():
    fig, ax = style.new_figure(4.5, 4.5)
    a = np.array([-0.3, -0.2, -0.1])
    art = draw_clone_vs_expert(ax, a, a + 0.01)
    np.testing.assert_allclose(art["points"].get_offsets(), np.column_stack([a, a + 0.01]))
    assert "rad/s" in ax.get_xlabel() and "rad/s" in ax.get_ylabel()
    update_clone_vs_expert(art, a, a)
    np.testing.assert_allclose(art["points"].get_offsets(), np.column_stack([a, a]))
    with pytest.raises(ValueError, match="same length"):
        draw_clone_vs_expert(ax, a, a[:2])
    fig2, ax2 = style.new_figure(4.5, 4.5)
    art2 = draw_clone_vs_expert(ax2, a, None)
    assert len(art2["points"].get_offsets()) == 0
    assert any("Exercise 6.2" in t.get_text() for t in ax2.texts)


def test_demo_states_and_policy_slice(world):
    fig, ax = style.new_figure(6.5, 3.2)
    art = draw_demo_states(ax, world.demos.states, band=world.band)
    assert len(art["points"].get_offsets()) == len(world.demos)
    fig, ax = style.new_figure(6.5, 3.2)
    grid = np.column_stack([np.linspace(-2, 2, 5), np.zeros(5)])
    clone = l5.lane_features(grid) @ world.w_clone
    art = draw_policy_slice(ax, grid[:, 0], l5.expert_action(grid), clone, world.band,
                            extra={"with recoveries": l5.lane_features(grid) @ world.w_recovery})
    np.testing.assert_allclose(art["clone"].get_ydata(), clone)
    assert "with recoveries" in art


def test_recovery_comparison_plot_shows_the_library_numbers(world):
    cmp = l5.cliffwalk.compare_recovery(world, epsilons=(0.02, 0.1), n_episodes=20)
    fig, ax = style.new_figure(7.0, 3.3)
    art = draw_recovery_comparison(ax, cmp)
    np.testing.assert_allclose(art["recovery"].lines[0].get_ydata(), cmp.mean["recovery"])
    assert "ε" in ax.get_xlabel()


def test_play_starts_at_the_end_like_the_step_slider(box):
    """jslink copies play.value onto the step slider when the page renders: both must show the whole path."""
    assert box.play.value == box.step_slider.value == box.step_slider.max


# --- the shared blitted refresh (lecture5.widgets._blit.blit_refresh) -------------------------------

def _rgb(png):
    import io

    from PIL import Image
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)


def test_blitted_frame_matches_a_full_render(box):
    """Moving the dot redraws only paths, dots, kicks and title; the frame equals a full redraw."""
    box.recovery_box.value = True
    box.step_slider.value = 57
    fast = _rgb(box.image.value)
    box.image.refresh_all()   # render everything afresh, then blit the moving artists once
    full = _rgb(box.image.value)
    assert fast.shape == full.shape == (int(3.6 * 90), int(8.5 * 90), 3)
    assert np.abs(fast - full).mean() < 1.0, "the blitted frame differs from a full render"
    # and the picture really changed with the step: the blit is not a stale frame
    box.step_slider.value = 150
    assert np.abs(_rgb(box.image.value) - fast).mean() > 0.05


def test_layout_is_frozen_after_the_first_draw(box):
    """A longer title must not make constrained layout move the axes under the cached background."""
    ax = box.figure.axes[0]
    before = ax.get_position().bounds
    box.artists["title"].set_text("a much longer title " * 4)
    box.image.refresh_all()
    assert ax.get_position().bounds == before
    assert box.figure.get_layout_engine() is None or \
        type(box.figure.get_layout_engine()).__name__ == "PlaceHolderLayoutEngine"


def test_refresh_all_picks_up_a_change_to_a_still_artist(box):
    png = box.image.value
    box.artists["band"].set_facecolor("black")
    box.image.refresh()       # the cached background still has the old colour
    assert box.image.value == png
    box.image.refresh_all()
    assert box.image.value != png


def test_the_three_boundaries_keep_one_colour_and_one_name_in_every_figure(world):
    """Band, lane edge and road edge: drawn in style.BOUNDARIES' colours by the cliff walk and the policy slice."""
    from matplotlib.colors import to_hex
    want = {k: to_hex(v["color"]) for k, v in style.BOUNDARIES.items()}
    assert len(set(want.values())) == 3, "one colour each"
    fig, ax = style.new_figure()
    art = draw_cliff_walk(ax, world.band, 200.0)
    assert to_hex(art["band"].get_facecolor()) == want["band"]
    labelled = {line.get_label(): to_hex(line.get_color()) for line in ax.get_lines()}
    assert labelled[style.BOUNDARIES["lane_edge"]["label"]] == want["lane_edge"]
    assert labelled[style.BOUNDARIES["road_edge"]["label"]] == want["road_edge"]
    edges = sorted(line.get_ydata()[0] for line in ax.get_lines() if to_hex(line.get_color()) == want["lane_edge"])
    assert edges == [-l5.lane.LANE_HALF_WIDTH, l5.lane.LANE_HALF_WIDTH]
    fig2, ax2 = style.new_figure()
    y = np.linspace(-2.0, 2.0, 41)
    out = draw_policy_slice(ax2, y, np.zeros_like(y), np.zeros_like(y), world.band)
    assert to_hex(out["band"].get_facecolor()) == want["band"]
    assert to_hex(out["lane_edge"].get_color()) == want["lane_edge"]

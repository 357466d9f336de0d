"""Chapter 9's simulation driven from Python: the DAgger clone next to BC, and the cost curves it shows."""

import io

import numpy as np
import pytest

from lecture5 import cliffwalk, dagger
from lecture5.lane import LanePolicy
from lecture5.plotting import dagger as pd
from lecture5.plotting import style
from lecture5.widgets.dagger import MAX_ROUNDS, TRAIN_SEED, WIDGET_EPISODES, WIDGET_HORIZONS, dagger_widget


@pytest.fixture(scope="module")
def world():
    return cliffwalk.make_world(0)


@pytest.fixture()
def box(world):
    return dagger_widget(epsilon=0.05, rounds=3, seed=2, world=world, warm=False)


def _path(box, name):
    x, y = box.artists["road"]["paths"][name].get_data()
    return np.asarray(x, float), np.asarray(y, float)


def _curve(box, slot="dagger"):
    x, y = box.artists["curves"]["curves"][slot].lines[0].get_data()
    return np.asarray(x, float), np.asarray(y, float)


def _png(box):
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(box.image.value)).convert("RGB"), float)


def test_widget_exposes_labelled_controls(box):
    for name in ("epsilon_slider", "rounds_slider", "seed_box", "next_button", "expert_box", "status",
                 "output", "image", "figure", "artists"):
        assert hasattr(box, name), name
    assert box.epsilon_slider.description and box.rounds_slider.description
    assert box.next_button.description and box.next_button.tooltip
    assert box.rounds_slider.max == MAX_ROUNDS == dagger.DAGGER_ROUNDS
    assert box.image.value[:8] == b"\x89PNG\r\n\x1a\n"
    assert not box.output.outputs


def test_paths_are_the_library_episodes_under_simulation_5s_kicks(box, world):
    run = dagger.dagger(0.05, MAX_ROUNDS, rng=np.random.default_rng(TRAIN_SEED), demos=world.demos)
    x, y = _path(box, "clone")
    np.testing.assert_allclose(y, np.clip(cliffwalk.run_episode(world, 0.05, seed=2).offsets, -2.6, 2.6))
    _, y_dagger = _path(box, "dagger")
    want = cliffwalk.run_episodes({"d": LanePolicy.linear(run.weights[3])}, 0.05, 2, world.band)["d"].offsets
    np.testing.assert_allclose(y_dagger, np.clip(want, -2.6, 2.6))
    assert _path(box, "expert")[1].size == 0                    # expert hidden by default
    assert "3 rounds" in box.status.value and "seed 2" in box.status.value


def test_the_curves_are_the_library_measurement(box, world):
    run = dagger.dagger(0.05, MAX_ROUNDS, rng=np.random.default_rng(TRAIN_SEED), demos=world.demos)
    want = dagger.learner_costs({"clone": world.policy("clone"), "dagger 3": LanePolicy.linear(run.weights[3])},
                                0.05, WIDGET_HORIZONS, world.band, WIDGET_EPISODES, seed=0)
    x, y = _curve(box, "clone")
    np.testing.assert_allclose(x, WIDGET_HORIZONS)
    np.testing.assert_allclose(y, want.mean("clone"))
    np.testing.assert_allclose(_curve(box)[1], want.mean("dagger 3"))
    bound = box.artists["curves"]["guides"]["bound"]
    h = np.asarray(bound.get_xdata(), float)
    np.testing.assert_allclose(bound.get_ydata(), 0.05 * h.round() ** 2)


def test_rounds_slider_moves_only_the_dagger_path_and_curve(box):
    clone_before, dagger_before, curve_before = _path(box, "clone")[1], _path(box, "dagger")[1], _curve(box)[1]
    png = box.image.value
    box.rounds_slider.value = 1
    assert np.array_equal(_path(box, "clone")[1], clone_before)
    assert not np.array_equal(_curve(box)[1], curve_before)
    assert box.image.value != png
    box.rounds_slider.value = 0                                  # round 0 is BC itself
    np.testing.assert_allclose(_path(box, "dagger")[1], _path(box, "clone")[1])
    np.testing.assert_allclose(_curve(box)[1], _curve(box, "clone")[1])
    assert "no round yet" in box.status.value
    assert not box.output.outputs
    assert dagger_before.size


def test_epsilon_retrains_dagger_and_remeasures(box, world):
    box.epsilon_slider.value = 0.1
    assert box.state["run"].epsilon == 0.1
    run = dagger.dagger(0.1, MAX_ROUNDS, rng=np.random.default_rng(TRAIN_SEED), demos=world.demos)
    for a, b in zip(box.state["run"].weights, run.weights):
        np.testing.assert_array_equal(a, b)
    base = dagger.learner_costs({"clone": world.policy("clone")}, 0.1, WIDGET_HORIZONS, world.band, WIDGET_EPISODES,
                                seed=0)
    np.testing.assert_allclose(_curve(box, "clone")[1], base.mean("clone"))
    np.testing.assert_allclose(_path(box, "clone")[1], np.clip(cliffwalk.run_episode(world, 0.1, seed=2).offsets, -2.6, 2.6))
    assert "ε = 0.10" in box.status.value
    assert not box.output.outputs


def test_new_seed_new_kicks_same_curves(box):
    before, curve = _path(box, "clone")[1].copy(), _curve(box)[1].copy()
    box.next_button.click()
    assert box.seed_box.value == 3
    assert not np.array_equal(_path(box, "clone")[1], before)
    np.testing.assert_array_equal(_curve(box)[1], curve)
    assert "seed 3" in box.status.value


def test_expert_box_shows_the_expert_under_the_same_kicks(box, world):
    box.expert_box.value = True
    np.testing.assert_allclose(_path(box, "expert")[1],
                               np.clip(cliffwalk.run_episode(world, 0.05, seed=2, policy="expert").offsets, -2.6, 2.6))
    box.expert_box.value = False
    assert _path(box, "expert")[1].size == 0


def test_a_failing_callback_reports_in_the_output_and_recovers(box):
    box.seed_box.value = -1                                      # numpy refuses negative seeds
    assert box.output.outputs and "ValueError" in box.output.outputs[0]["text"]
    box.seed_box.value = 4
    assert not box.output.outputs


def test_blitted_frame_matches_a_full_render(box):
    box.rounds_slider.value = 2
    box.epsilon_slider.value = 0.08
    fast = _png(box)
    box.image.full_refresh()
    full = _png(box)
    box.image.refresh()
    assert fast.shape == full.shape
    assert np.mean(np.abs(fast - full)) < 1.0


def test_widget_rejects_bad_arguments():
    with pytest.raises(ValueError, match="epsilon"):
        dagger_widget(epsilon=0.5)
    with pytest.raises(ValueError, match="rounds"):
        dagger_widget(rounds=MAX_ROUNDS + 1)


def test_notebook_figure_has_both_costs_and_every_learner():
    costs = dagger.compare_learners(0.05, n_rounds=2, horizons=(25, 100, 400), n_episodes=100)
    fig, axes, artists = pd.dagger_cost_figure(costs)
    assert axes[0].get_yscale() == "log" and axes[1].get_yscale() == "linear"
    labels = [t.get_text() for t in axes[1].get_legend().get_texts()]
    for name in costs.names:
        assert dagger.learner_label(name) in labels
    assert any("ε·H²" in t for t in labels) and any("ε·H " in t + " " for t in labels)
    x, y = artists[1]["curves"]["clone"].lines[0].get_data()
    np.testing.assert_allclose(y, costs.mean("clone", "off_road"))
    assert fig.texts and "ε·H²" in fig.texts[0].get_text()
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_road_has_three_paths_and_a_legend_below():
    fig, ax = style.new_figure(8, 3)
    art = pd.draw_dagger_road(ax, (-0.4, 0.4), 200.0)
    assert set(art["paths"]) == {"clone", "dagger", "expert"} and set(art["dots"]) == set(art["paths"])
    assert "DAgger clone" in [t.get_text() for t in ax.get_legend().get_texts()]
    import matplotlib.pyplot as plt

    plt.close(fig)


# -- each ε computed once: a cached ε shows what a fresh computation shows -----------------------------

def _shown(box):
    return {"paths": {n: _path(box, n) for n in box.artists["road"]["paths"]},
            "curves": {s: _curve(box, s) for s in ("clone", "recovery", "dagger", "expert")},
            "status": box.status.value, "weights": [np.asarray(w) for w in box.state["run"].weights]}


def _assert_same(a, b):
    assert a["status"] == b["status"]
    for part in ("paths", "curves"):
        assert a[part].keys() == b[part].keys()
        for name in a[part]:
            for x, y in zip(a[part][name], b[part][name]):
                np.testing.assert_array_equal(x, y)
    for x, y in zip(a["weights"], b["weights"]):
        np.testing.assert_array_equal(x, y)


def test_a_cached_epsilon_shows_exactly_what_a_fresh_widget_computes(world):
    box = dagger_widget(epsilon=0.05, rounds=2, seed=4, world=world, warm=False)
    box.epsilon_slider.value = 0.12
    entry = box.by_epsilon.get(0.12)
    box.epsilon_slider.value = 0.05
    box.epsilon_slider.value = 0.12                      # from the cache this time
    assert box.by_epsilon.get(0.12) is entry and box.state["run"] is entry["run"]
    fresh = dagger_widget(epsilon=0.12, rounds=2, seed=4, world=world, warm=False)
    _assert_same(_shown(box), _shown(fresh))
    assert not box.output.outputs


def test_the_fixed_learners_and_a_round_measured_apart_equal_one_batch(world):
    box = dagger_widget(epsilon=0.08, rounds=3, seed=2, world=world, warm=False)
    run = dagger.dagger(0.08, MAX_ROUNDS, rng=np.random.default_rng(TRAIN_SEED), demos=world.demos)
    together = dagger.learner_costs({"clone": world.policy("clone"), "recovery": world.policy("recovery"),
                                     "expert": LanePolicy.expert(), "dagger 3": LanePolicy.linear(run.weights[3])},
                                    0.08, WIDGET_HORIZONS, world.band, WIDGET_EPISODES, seed=0)
    shown = box.state["costs"]
    for name in together.names:
        for cost in ("outside", "off_road"):
            np.testing.assert_array_equal(shown.mean(name, cost), together.mean(name, cost))


def test_the_neighbours_are_computed_ahead_and_a_move_to_one_only_redraws(world, monkeypatch):
    from lecture5.widgets import dagger as wd

    box = dagger_widget(epsilon=0.05, rounds=1, seed=2, world=world)
    box.by_epsilon.thread.join(timeout=60)
    assert all(e in box.by_epsilon for e in (0.03, 0.04, 0.06, 0.07)) and 0.08 not in box.by_epsilon

    trained, measure = [], wd._measure
    monkeypatch.setattr(wd, "_measure", lambda w, eps: trained.append(eps) or measure(w, eps))
    box.epsilon_slider.value = 0.06
    box.by_epsilon.thread.join(timeout=60)         # the next neighbour out, 0.08, in the background
    assert not box.output.outputs, box.output.outputs
    assert box.state["run"].epsilon == 0.06 and "ε = 0.06" in box.status.value
    assert trained == [0.08], trained               # 0.06 itself came from the cache


def test_the_neighbours_stay_inside_the_sliders_range(world):
    grid = dagger_widget(epsilon=0.2, rounds=0, world=world, warm=False).by_epsilon
    assert grid.neighbours(0.2) == [0.19, 0.18]
    assert grid.neighbours(0.0) == [0.01, 0.02]
    assert grid.neighbours(0.1) == [0.11, 0.09, 0.12, 0.08]

"""Chapters 8–9: the cliff-cost arrays, their drawing, the ε-slider widget, and the ladder figure."""

from __future__ import annotations

import io

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import lecture5 as l5  # noqa: E402
from lecture5.plotting import compounding as cp  # noqa: E402
from lecture5.plotting.ladder import LADDER, draw_ladder  # noqa: E402
from lecture5.plotting.style import COLORS, new_figure  # noqa: E402
from lecture5.widgets.compounding import cliff_cost_widget  # noqa: E402


# --------------------------------------------------------------------------- compounding: figure data

def test_cliff_cost_std_matches_a_large_simulation():
    rng = np.random.default_rng(0)
    for eps, H in [(0.02, 50), (0.1, 5), (0.3, 40), (0.005, 300)]:
        first_slip = rng.geometric(eps, size=200_000)
        cost = np.clip(H - first_slip + 1, 0, None)
        assert l5.compounding.cliff_cost_std(eps, H) == pytest.approx(cost.std(), rel=0.02)


def test_cliff_cost_std_edge_cases():
    assert l5.compounding.cliff_cost_std(0.0, 10) == 0.0
    assert l5.compounding.cliff_cost_std(1.0, 10) == 0.0
    assert l5.compounding.cliff_cost_std(0.5, 1) == pytest.approx(0.5)


def test_cost_ratio_states_both_numbers():
    r = l5.compounding.cost_ratio(0.02, 50, 200)
    assert r["naive"] == pytest.approx(4.0)
    assert r["bound"] == pytest.approx(16.0)
    assert 7.9 < r["model"] < 8.2          # the model grows far less than the bound
    # while εH ≪ 1 the model grows quadratically: J ≈ ε·H(H+1)/2
    assert l5.compounding.cost_ratio(1e-5, 50, 200)["model"] == pytest.approx(200 * 201 / (50 * 51), rel=1e-3)


def test_cliff_curves_are_consistent_and_capped():
    c = l5.compounding.cliff_curves(0.05, n_episodes=500, rng=np.random.default_rng(1))
    assert c.h_measured.tolist() == list(l5.compounding.MEASURED_HORIZONS)
    assert (c.exact <= c.ceiling + 1e-9).all()
    assert (c.exact >= c.naive - 1e-9).all()          # staying lost costs at least the mistakes
    assert np.all(np.diff(c.horizon) > 0)
    assert c.mean.shape == c.sem.shape == c.h_measured.shape
    exact = l5.expected_cliff_cost(0.05, c.h_measured)
    assert np.all(np.abs(c.mean - exact) <= 5 * c.sem + 1e-9)


def test_cliff_curves_takes_outside_measurements_and_validates_them():
    c = l5.compounding.cliff_curves(0.02, [10, 20], n_episodes=None, mean=[1.0, 2.0], sem=[0.1, 0.2])
    assert c.mean.tolist() == [1.0, 2.0]
    assert l5.compounding.cliff_curves(0.02, [10, 20], n_episodes=None).mean is None
    with pytest.raises(ValueError, match="both"):
        l5.compounding.cliff_curves(0.02, [10, 20], mean=[1.0, 2.0])
    with pytest.raises(ValueError, match="one entry per horizon"):
        l5.compounding.cliff_curves(0.02, [10, 20], mean=[1.0], sem=[0.1])


def test_measure_cliff_costs_is_reproducible():
    a = l5.compounding.measure_cliff_costs(0.02, [5, 50], 300, np.random.default_rng(4))
    b = l5.compounding.measure_cliff_costs(0.02, [5, 50], 300, np.random.default_rng(4))
    c = l5.compounding.measure_cliff_costs(0.02, [5, 50], 300, np.random.default_rng(5))
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert not np.array_equal(a[0], c[0])


# --------------------------------------------------------------------------- plotting

def _errorbar_state(container):
    data_line, caplines, barcols = container.lines
    x, y = (np.asarray(v, float) for v in data_line.get_data())
    segs = np.array([np.asarray(s) for s in barcols[0].get_segments()])
    caps = [np.asarray(c.get_ydata(), float) for c in caplines]
    return x, y, segs, caps


def test_figure_has_two_labelled_panels_legend_and_caption():
    c = l5.compounding.cliff_curves(0.02, n_episodes=200, rng=np.random.default_rng(0))
    fig, axes, artists = cp.cliff_cost_figure(c)
    assert len(axes) == 2 and axes[1].get_yscale() == "log" and axes[0].get_yscale() == "linear"
    for ax in axes:
        assert "steps" in ax.get_xlabel() and "steps" in ax.get_ylabel()
    labels = [t.get_text() for t in axes[1].get_legend().get_texts()]
    assert any("ε·H²" in t for t in labels) and any("ε·H" == t.split()[-1] for t in labels)
    assert any(t.get_text() == cp.CAPTION for t in fig.texts)
    palette = {v.lower() for v in COLORS.values()}
    for name in ("exact", "naive", "bound", "ceiling"):
        assert matplotlib.colors.to_hex(artists[0][name].get_color()) in palette


def test_errorbars_span_mean_plus_minus_sem():
    c = l5.compounding.cliff_curves(0.02, n_episodes=200, rng=np.random.default_rng(0))
    fig, ax = new_figure()
    art = cp.draw_cliff_cost(ax, c, log=True)
    x, y, segs, caps = _errorbar_state(art["measured"])
    assert np.allclose(x, c.h_measured) and np.allclose(y, c.mean)
    assert np.allclose(segs[:, 0, 1], c.mean - c.sem) and np.allclose(segs[:, 1, 1], c.mean + c.sem)
    assert np.allclose(caps[0], c.mean - c.sem) and np.allclose(caps[1], c.mean + c.sem)


def test_without_a_measurement_the_points_are_empty():
    c = l5.compounding.cliff_curves(0.02, [10, 20], n_episodes=None)
    fig, ax = new_figure()
    art = cp.draw_cliff_cost(ax, c)
    _, y, _, _ = _errorbar_state(art["measured"])
    assert np.isnan(y).all()
    assert np.isfinite(art["exact"].get_ydata()).all()


def test_linear_panel_shows_the_bend():
    """On the linear panel the exact curve is convex at first, then straight with slope ≈ 1."""
    c = l5.compounding.cliff_curves(0.02, n_episodes=None, h_max=2000)
    slope = np.gradient(c.exact, c.horizon)
    early = slope[c.horizon <= 10]
    late = slope[c.horizon >= 1000]
    assert early.max() < 0.25 and np.all(np.abs(late - 1) < 0.01)


# --------------------------------------------------------------------------- widget

@pytest.fixture(scope="module")
def box():
    return cliff_cost_widget(epsilon=0.02, n_episodes=1000, seed=0)


def _panel_state(box, i):
    art = box.artists[i]
    x, y, segs, caps = _errorbar_state(art["measured"])
    lines = {n: np.asarray(art[n].get_ydata(), float).copy() for n in ("exact", "naive", "bound")}
    return {"y": y.copy(), "segs": segs.copy(), "caps": [c.copy() for c in caps], **lines,
            "cross": float(np.asarray(art["crossover"].get_xdata())[0]), "png": box.image.value}


def test_moving_epsilon_changes_points_error_bars_and_curves(box):
    box.epsilon_slider.value = 0.02
    before = [_panel_state(box, i) for i in (0, 1)]
    box.epsilon_slider.value = 0.1
    after = [_panel_state(box, i) for i in (0, 1)]
    for b, a in zip(before, after):
        assert not np.allclose(b["y"], a["y"])
        assert not np.allclose(b["segs"], a["segs"])
        assert not np.allclose(b["caps"][1], a["caps"][1])
        for name in ("exact", "naive", "bound"):
            assert not np.allclose(b[name], a[name]), name
        assert b["cross"] == pytest.approx(50.0) and a["cross"] == pytest.approx(10.0, rel=0.02)
    assert before[0]["png"] != after[0]["png"]
    assert not box.output.outputs, box.output.outputs
    # the new points are a measurement at the new ε
    c = box.curves
    assert c.epsilon == pytest.approx(box.epsilon_slider.value)
    exact = l5.expected_cliff_cost(c.epsilon, c.h_measured)
    assert np.all(np.abs(c.mean - exact) <= 5 * c.sem + 1e-9)
    assert np.allclose(after[1]["naive"], c.epsilon * c.horizon)


def test_same_epsilon_and_seed_give_the_same_points(box):
    box.epsilon_slider.value = 0.02
    first = _panel_state(box, 1)
    box.epsilon_slider.value = 0.05
    box.epsilon_slider.value = 0.02
    assert np.array_equal(first["y"], _panel_state(box, 1)["y"])


def test_more_episodes_shrink_the_error_bars(box):
    box.epsilon_slider.value = 0.02
    box.episodes_dropdown.value = 1000
    sem_1k = box.curves.sem.copy()
    box.episodes_dropdown.value = 10000
    ratio = np.median(sem_1k / box.curves.sem)
    box.episodes_dropdown.value = 1000
    assert 2.5 < ratio < 4.0          # √10 ≈ 3.16


def test_resample_draws_new_points_but_keeps_the_curves(box):
    box.epsilon_slider.value = 0.02
    seed, before = box.seed, _panel_state(box, 0)
    box.resample_button.click()
    after = _panel_state(box, 0)
    assert box.seed == seed + 1
    assert not np.array_equal(before["y"], after["y"])
    assert np.array_equal(before["exact"], after["exact"])
    assert str(box.seed) in box.status.value


def test_blitted_frame_matches_a_full_render(box):
    from PIL import Image

    box.epsilon_slider.value = 0.05
    fast = np.asarray(Image.open(io.BytesIO(box.image.value)).convert("RGB"), float)
    box.image.full_refresh()
    full = np.asarray(Image.open(io.BytesIO(box.image.value)).convert("RGB"), float)
    box.image.refresh()
    assert fast.shape == full.shape
    assert np.mean(np.abs(fast - full)) < 1.0          # same picture, up to antialiasing


def test_controls_are_labelled(box):
    assert box.epsilon_slider.description and box.epsilon_slider.readout
    assert box.episodes_dropdown.description
    assert box.resample_button.description and box.resample_button.tooltip


def test_widget_rejects_bad_arguments():
    with pytest.raises(ValueError, match="epsilon"):
        cliff_cost_widget(epsilon=0.9)
    with pytest.raises(ValueError, match="n_episodes"):
        cliff_cost_widget(n_episodes=7)


def test_show_does_nothing_while_autograding(monkeypatch):
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    built = []
    assert l5.widgets.show(lambda **kw: built.append(kw)) is None
    assert not built


# --------------------------------------------------------------------------- ladder

def test_ladder_draws_every_rung_and_a_dashed_next_step():
    fig, ax = new_figure(7.5, 6.0)
    art = draw_ladder(ax, highlight=2)
    assert len(art["boxes"]) == len(LADDER) and len(art["arrows"]) == len(LADDER) - 1
    texts = [b.get_text() for b in art["boxes"]]
    assert texts[0].startswith("MDP") and "DAgger" in texts[-1]
    # the course's notation: the tuple (S, A, P, R, γ), the cliff's εH²/2 under the bound εH²
    assert "(S, A, P, R, γ)" in texts[0]
    assert "εH²/2" in texts[-2] and "≤ εH²" in texts[-2]
    assert art["boxes"][-1].get_bbox_patch().get_linestyle() == "--"
    assert art["boxes"][2].get_bbox_patch().get_linewidth() > art["boxes"][1].get_bbox_patch().get_linewidth()
    fig.canvas.draw()


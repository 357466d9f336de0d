"""Behavior cloning by least squares, and the lane-keeping world it is trained in (lecture5.cloning, lecture5.lane)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lecture5 as l5


# --- fit_bc / predict -------------------------------------------------------------------------

def test_fit_bc_recovers_exact_weights():
    X = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [2.0, 1.0, 1.0], [1.0, 3.0, 1.0]])
    w = np.array([0.5, -1.5, 0.25])
    np.testing.assert_allclose(l5.fit_bc(X, X @ w), w, atol=1e-12)


def test_fit_bc_is_the_least_squares_solution_of_noisy_data():
    X = np.array([[0.0, 1.0], [1.0, 1.0], [2.0, 1.0]])
    y = np.array([0.0, 2.0, 1.0])
    # slope and intercept of the least-squares line through (0, 0), (1, 2), (2, 1)
    np.testing.assert_allclose(l5.fit_bc(X, y), [0.5, 0.5], atol=1e-12)


def test_fit_bc_minimum_norm_on_rank_deficient_features():
    X = np.array([[1.0, 1.0], [2.0, 2.0]])   # two identical columns
    np.testing.assert_allclose(l5.fit_bc(X, [2.0, 4.0]), [1.0, 1.0], atol=1e-12)


def test_fit_bc_multi_output():
    X = np.eye(3)
    Y = np.arange(6.0).reshape(3, 2)
    np.testing.assert_allclose(l5.fit_bc(X, Y), Y)


@pytest.mark.parametrize("states, actions, words", [
    (np.zeros(3), np.zeros(3), "2-D array"),
    (np.zeros((0, 2)), np.zeros(0), "N >= 1"),
    (np.zeros((3, 2)), np.zeros(4), "N = 3 rows"),
    (np.array([[np.nan, 1.0]]), np.zeros(1), "finite"),
])
def test_fit_bc_errors_name_what_was_expected(states, actions, words):
    with pytest.raises(ValueError, match=words):
        l5.fit_bc(states, actions)


def test_predict_checks_the_number_of_weights():
    with pytest.raises(ValueError, match="3 feature columns but w has 2"):
        l5.predict(np.ones((2, 3)), np.ones(2))


# --- the lane world ---------------------------------------------------------------------------

def test_lane_features_add_a_bias_column():
    np.testing.assert_array_equal(l5.lane_features([[0.1, -0.2], [0.3, 0.0]]), [[0.1, -0.2, 1.0], [0.3, 0.0, 1.0]])
    assert l5.cloning.LANE_FEATURES == ("offset", "heading", "bias")


def test_lane_features_reject_other_shapes():
    with pytest.raises(ValueError, match=r"\(offset, heading\)"):
        l5.lane_features(np.zeros((4, 3)))


def test_road_yaw_is_the_crosswind_inside_the_lane_and_pushes_outwards_beyond_it():
    y = np.array([-0.5, -0.2, 0.0, 0.3, 0.5])
    np.testing.assert_allclose(l5.lane.road_yaw(y), l5.lane.CROSSWIND)
    np.testing.assert_allclose(l5.lane.road_yaw([0.75, -1.5]), [0.3 + 3.0 * 0.25, 0.3 - 3.0 * 1.0])


@settings(max_examples=50, deadline=None)
@given(st.floats(-3, 3))
def test_shoulder_push_is_odd_and_grows_outwards(y):
    push = l5.lane.road_yaw([y])[0] - l5.lane.CROSSWIND
    assert push == pytest.approx(-(l5.lane.road_yaw([-y])[0] - l5.lane.CROSSWIND), abs=1e-12)
    assert push * y >= 0.0   # always outwards (or zero)


@settings(max_examples=50, deadline=None)
@given(st.floats(-l5.lane.LANE_HALF_WIDTH, l5.lane.LANE_HALF_WIDTH), st.floats(-0.3, 0.3))
def test_expert_is_linear_in_the_features_inside_the_lane(y, theta):
    s = np.array([[y, theta]])
    assert l5.expert_action(s)[0] == pytest.approx(float(l5.lane_features(s)[0] @ l5.lane.EXPERT_GAINS), abs=1e-12)


def test_expert_steers_harder_than_its_lane_rule_beyond_the_edge():
    s = l5.lane.off_lane_states()
    lane_rule = l5.lane_features(s) @ l5.lane.EXPERT_GAINS
    assert np.all(l5.expert_action(s) < lane_rule - 0.2)


def test_expert_noise_is_seeded_and_validated():
    s = np.zeros((5, 2))
    a = l5.expert_action(s, noise=0.1, rng=np.random.default_rng(3))
    b = l5.expert_action(s, noise=0.1, rng=np.random.default_rng(3))
    np.testing.assert_array_equal(a, b)
    assert np.std(a) > 0
    with pytest.raises(ValueError, match="noise"):
        l5.expert_action(s, noise=-1.0)


def test_lane_step_literal():
    # y' = 0.2 + 0.1 * 10 * 0.05 = 0.25; θ' = 0.05 + 0.1 * (0.1 + 0.3) = 0.09
    np.testing.assert_allclose(l5.lane_step([[0.2, 0.05]], [0.1]), [[0.25, 0.09]])
    with pytest.raises(ValueError, match="one action per state"):
        l5.lane_step(np.zeros((2, 2)), [0.0])


@pytest.mark.parametrize("start", [(0.4, 0.0), (-1.5, 0.0), (1.8, -0.1)])
def test_expert_closed_loop_returns_to_the_centre(start):
    s = np.array([start])
    for _ in range(150):
        s = l5.lane_step(s, l5.expert_action(s))
    assert abs(s[0, 0]) < 1e-3 and abs(s[0, 1]) < 1e-3


# --- demonstrations ---------------------------------------------------------------------------

def test_expert_demos_shapes_and_reproducibility():
    a = l5.expert_demos(n_episodes=3, horizon=7, rng=np.random.default_rng(1))
    b = l5.expert_demos(n_episodes=3, horizon=7, rng=np.random.default_rng(1))
    assert a.states.shape == (21, 2) and a.actions.shape == (21,) and len(a) == 21
    np.testing.assert_array_equal(a.states, b.states)
    np.testing.assert_array_equal(a.actions, b.actions)


def test_clean_demos_stay_in_the_lane_and_recovery_demos_leave_it():
    clean = l5.expert_demos(rng=np.random.default_rng(0))
    assert np.abs(clean.offsets).max() < l5.lane.LANE_HALF_WIDTH
    rec = l5.expert_demos(kick_prob=0.1, rng=np.random.default_rng(0))
    assert np.abs(rec.offsets).max() > 2 * l5.lane.LANE_HALF_WIDTH


def test_recovery_demos_label_the_experts_correction_not_the_kicked_action():
    rec = l5.expert_demos(noise=0.0, kick_prob=0.3, rng=np.random.default_rng(5))
    np.testing.assert_allclose(rec.actions, l5.expert_action(rec.states), atol=1e-12)


def test_within_keeps_only_states_in_the_band():
    d = l5.Demos(np.array([[0.1, 0.0], [0.6, 0.0], [-0.5, 0.1]]), np.array([1.0, 2.0, 3.0]))
    kept = d.within(0.5)
    np.testing.assert_array_equal(kept.actions, [1.0, 3.0])


def test_expert_demos_validate_arguments():
    with pytest.raises(ValueError, match="kick_prob"):
        l5.expert_demos(kick_prob=1.5)
    with pytest.raises(ValueError, match="n_episodes"):
        l5.expert_demos(n_episodes=0)


# --- cloning the expert -----------------------------------------------------------------------

def test_bc_on_lane_demos_recovers_the_experts_lane_rule():
    d = l5.expert_demos(rng=np.random.default_rng(0))
    w = l5.fit_bc(d.features, d.actions)
    np.testing.assert_allclose(w, l5.lane.EXPERT_GAINS, atol=0.02)
    assert np.sqrt(np.mean((d.features @ w - d.actions) ** 2)) < 0.02   # about the expert's noise


def test_lane_clone_under_corrects_beyond_the_lane():
    d = l5.expert_demos(rng=np.random.default_rng(0))
    w = l5.fit_bc(d.features, d.actions)
    s = l5.lane.off_lane_states()
    clone, expert = l5.lane_features(s) @ w, l5.expert_action(s)
    assert np.all(np.abs(clone) < np.abs(expert))
    assert np.sqrt(np.mean((clone - expert) ** 2)) > 1.0


def test_off_lane_states_lie_beyond_the_edge():
    s = l5.lane.off_lane_states(4, 0.6, 0.9)
    np.testing.assert_allclose(s, [[0.6, 0.0], [0.7, 0.0], [0.8, 0.0], [0.9, 0.0]])

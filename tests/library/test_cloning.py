"""Behavior cloning by least squares (lecture5.cloning), and the clone of the lane world's expert."""

import numpy as np
import pytest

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


# --- the lane features -----------------------------------------------------------------------

def test_lane_features_add_a_bias_column():
    np.testing.assert_array_equal(l5.lane_features([[0.1, -0.2], [0.3, 0.0]]), [[0.1, -0.2, 1.0], [0.3, 0.0, 1.0]])
    assert l5.cloning.LANE_FEATURES == ("offset", "heading", "bias")


def test_lane_features_reject_other_shapes():
    with pytest.raises(ValueError, match=r"\(offset, heading\)"):
        l5.lane_features(np.zeros((4, 3)))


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

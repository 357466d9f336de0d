"""The compounding-error model: closed form, Monte Carlo, the two reference curves, and
their validation."""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lecture5.compounding import bc_bound, expected_cliff_cost, naive_cost, simulate_cliff_cost

FUNCTIONS = [expected_cliff_cost, naive_cost, bc_bound,
             lambda e, h: simulate_cliff_cost(e, h, 10, rng=np.random.default_rng(0))]
BAD_EPSILONS = [-0.01, 1.01, np.nan, "0.1", True, None]
BAD_HORIZONS = [0, -3, 2.5, "10", True, None]


def explicit_sum(epsilon, horizon):
    """The definition, one step at a time: Σ_{t=1}^{H} (1 − (1−ε)^t)."""
    total = 0.0
    for t in range(1, horizon + 1):
        total += 1.0 - (1.0 - epsilon) ** t
    return total


def exact_fraction(epsilon, horizon):
    """The same sum in exact rational arithmetic (ε taken as the exact binary float).

    Uses the geometric-series identity Σ_{t=1}^{H} q^t = q (1 − q^H) / (1 − q), which is
    exact in rationals (no rounding, so no cancellation), and is checked against the
    term-by-term rational sum for small H in test_exact_reference_is_the_sum.
    """
    eps = Fraction(epsilon)
    if eps == 0:
        return Fraction(0)
    stay = 1 - eps
    return horizon - stay * (1 - stay ** horizon) / eps


def test_exact_reference_is_the_sum():
    for epsilon in (1e-9, 0.02, 0.7):
        for horizon in (1, 2, 9):
            stay = 1 - Fraction(epsilon)
            assert exact_fraction(epsilon, horizon) == sum(1 - stay ** t for t in range(1, horizon + 1))


# --------------------------------------------------------------------------- closed form

@pytest.mark.parametrize("epsilon", [0.001, 0.02, 0.1, 0.5, 0.9])
@pytest.mark.parametrize("horizon", [1, 2, 7, 50, 200])
def test_closed_form_equals_explicit_sum(epsilon, horizon):
    assert expected_cliff_cost(epsilon, horizon) == pytest.approx(explicit_sum(epsilon, horizon), rel=1e-10)


@pytest.mark.parametrize("epsilon", [1e-15, 1e-12, 1e-9, 1e-6, 1e-4])
@pytest.mark.parametrize("horizon", [1, 2, 10, 200, 3000])
def test_closed_form_is_accurate_for_tiny_epsilon(epsilon, horizon):
    # The naive closed form H - (1-ε)(1-(1-ε)^H)/ε cancels catastrophically here
    # (28% wrong at ε = 1e-9, H = 200); the library must stay at rounding level.
    exact = exact_fraction(epsilon, horizon)
    got = expected_cliff_cost(epsilon, horizon)
    assert abs(Fraction(got) - exact) <= 1e-12 * exact


@settings(max_examples=50, deadline=None)
@given(epsilon=st.floats(1e-12, 1.0), horizon=st.integers(1, 400))
def test_closed_form_matches_exact_arithmetic(epsilon, horizon):
    exact = exact_fraction(epsilon, horizon)
    assert abs(Fraction(expected_cliff_cost(epsilon, horizon)) - exact) <= 1e-11 * exact


def test_known_value_at_50():
    assert expected_cliff_cost(0.02, 50) == pytest.approx(18.8443, abs=1e-4)


def test_edges_epsilon_zero_and_one():
    H = np.array([1, 5, 200])
    np.testing.assert_array_equal(expected_cliff_cost(0.0, H), 0.0)   # never slips
    np.testing.assert_array_equal(expected_cliff_cost(1.0, H), H)     # off from step 1: every step costs
    assert expected_cliff_cost(1.0, 1) == 1.0
    assert expected_cliff_cost(0.0, 1) == 0.0


def test_scalar_in_scalar_out():
    assert isinstance(expected_cliff_cost(0.1, 10), float)
    assert isinstance(naive_cost(0.1, 10), float)
    assert isinstance(bc_bound(0.1, 10), float)


def test_array_horizons():
    H = np.arange(1, 301)
    costs = expected_cliff_cost(0.02, H)
    assert costs.shape == H.shape
    np.testing.assert_allclose(costs, [explicit_sum(0.02, int(h)) for h in H], rtol=1e-10)
    grid = expected_cliff_cost(0.1, [[1, 2], [3, 4]])
    assert grid.shape == (2, 2)
    assert grid[1, 1] == pytest.approx(explicit_sum(0.1, 4))
    # integer-valued floats, as np.linspace gives, are horizons too
    np.testing.assert_allclose(expected_cliff_cost(0.1, np.linspace(10, 30, 3)),
                               expected_cliff_cost(0.1, [10, 20, 30]))


def test_array_epsilons_broadcast_against_horizons():
    eps = np.array([[0.0], [0.01], [0.5]])
    H = np.array([1, 10, 100])
    table = expected_cliff_cost(eps, H)
    assert table.shape == (3, 3)
    for i, e in enumerate(eps[:, 0]):
        for j, h in enumerate(H):
            assert table[i, j] == pytest.approx(explicit_sum(float(e), int(h)), rel=1e-10, abs=1e-15)
    np.testing.assert_allclose(naive_cost(eps, H), eps * H)
    np.testing.assert_allclose(bc_bound(eps, H), eps * H ** 2)


def test_shapes_that_do_not_broadcast():
    with pytest.raises(ValueError, match=r"must broadcast.*\(2,\) and \(3,\)"):
        expected_cliff_cost([0.1, 0.2], [1, 2, 3])


# --------------------------------------------------------------------------- the lecture's comparison

def test_quadrupling_the_horizon():
    ratio = expected_cliff_cost(0.02, 200) / expected_cliff_cost(0.02, 50)
    assert ratio == pytest.approx(8.06, abs=0.005)
    assert bc_bound(0.02, 200) / bc_bound(0.02, 50) == pytest.approx(16.0)
    assert naive_cost(0.02, 200) / naive_cost(0.02, 50) == pytest.approx(4.0)


def test_naive_and_bound_values():
    assert naive_cost(0.02, 50) == pytest.approx(1.0)
    assert naive_cost(0.1, 7) == pytest.approx(0.7)
    assert bc_bound(0.02, 50) == pytest.approx(50.0)
    assert bc_bound(0.02, 200) == pytest.approx(800.0)
    np.testing.assert_allclose(naive_cost(0.5, [1, 2, 3]), [0.5, 1.0, 1.5])
    np.testing.assert_allclose(bc_bound(0.5, [1, 2, 3]), [0.5, 2.0, 4.5])


@pytest.mark.parametrize("epsilon, horizon", [(1e-4, 100), (1e-3, 50), (1e-5, 1000)])
def test_quadratic_regime(epsilon, horizon):
    assert epsilon * horizon <= 0.05
    assert expected_cliff_cost(epsilon, horizon) == pytest.approx(epsilon * horizon ** 2 / 2, rel=0.1)


@pytest.mark.parametrize("epsilon, horizon", [(0.1, 1000), (0.02, 5000), (0.5, 100)])
def test_linear_regime(epsilon, horizon):
    assert epsilon * horizon >= 50
    assert expected_cliff_cost(epsilon, horizon) == pytest.approx(horizon - 1 / epsilon, rel=0.1)


@settings(max_examples=50, deadline=None)
@given(epsilon=st.floats(0.0, 1.0), horizon=st.integers(1, 2000))
def test_cost_is_sandwiched(epsilon, horizon):
    cost = expected_cliff_cost(epsilon, horizon)
    # every step's slip probability is at least ε, and the cost can never exceed H or ε H (H+1)/2
    slack = 1e-9 * max(1.0, cost)
    assert naive_cost(epsilon, horizon) - slack <= cost <= min(horizon, bc_bound(epsilon, horizon)) + slack
    assert cost <= epsilon * horizon * (horizon + 1) / 2 + slack
    # one more step never costs less
    assert expected_cliff_cost(epsilon, horizon + 1) >= cost - slack


# --------------------------------------------------------------------------- Monte Carlo

@pytest.mark.parametrize("epsilon, horizon", [(0.02, 50), (0.02, 200), (0.001, 100), (0.1, 30), (0.5, 5), (0.9, 3)])
def test_monte_carlo_within_four_standard_errors(epsilon, horizon):
    mean, sem = simulate_cliff_cost(epsilon, horizon, 50_000, rng=np.random.default_rng(1234))
    exact = expected_cliff_cost(epsilon, horizon)
    assert sem > 0
    assert abs(mean - exact) < 4 * sem


def test_monte_carlo_standard_error_is_honest():
    # the reported standard error matches the spread of independent estimates
    means = [simulate_cliff_cost(0.02, 50, 500, rng=np.random.default_rng(seed))[0] for seed in range(200)]
    _, sem = simulate_cliff_cost(0.02, 50, 500, rng=np.random.default_rng(999))
    assert np.std(means, ddof=1) == pytest.approx(sem, rel=0.25)


def step_by_step_episode_costs(epsilon, horizon, n_episodes, rng):
    """The model as stated, one ε-coin per step, in plain Python."""
    costs = []
    for _ in range(n_episodes):
        off, cost = False, 0
        for _t in range(horizon):
            if not off and rng.random() < epsilon:
                off = True
            cost += off
        costs.append(cost)
    return np.array(costs, dtype=float)


def test_geometric_shortcut_matches_step_by_step_model():
    rng = np.random.default_rng(3)
    costs = step_by_step_episode_costs(0.05, 40, 4000, rng)
    mean_loop, sem_loop = costs.mean(), costs.std(ddof=1) / np.sqrt(costs.size)
    mean_vec, sem_vec = simulate_cliff_cost(0.05, 40, 4000, rng=np.random.default_rng(4))
    assert abs(mean_loop - expected_cliff_cost(0.05, 40)) < 4 * sem_loop
    assert abs(mean_loop - mean_vec) < 4 * np.hypot(sem_loop, sem_vec)


def test_monte_carlo_seeded_and_edges():
    a = simulate_cliff_cost(0.1, 20, 1000, rng=np.random.default_rng(5))
    b = simulate_cliff_cost(0.1, 20, 1000, rng=np.random.default_rng(5))
    c = simulate_cliff_cost(0.1, 20, 1000, rng=np.random.default_rng(6))
    assert a == b and a != c
    assert simulate_cliff_cost(0.0, 20, 100) == (0.0, 0.0)
    assert simulate_cliff_cost(1.0, 20, 100, rng=np.random.default_rng(0)) == (20.0, 0.0)
    mean, sem = simulate_cliff_cost(0.3, 20, 1, rng=np.random.default_rng(0))
    assert sem == 0.0 and 0 <= mean <= 20


@pytest.mark.parametrize("n_episodes", [0, -1, 2.5, "100", True])
def test_monte_carlo_rejects_bad_episode_counts(n_episodes):
    with pytest.raises(ValueError, match="n_episodes must be a positive integer"):
        simulate_cliff_cost(0.1, 10, n_episodes)


# --------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("fn", FUNCTIONS, ids=["expected", "naive", "bound", "simulate"])
@pytest.mark.parametrize("epsilon", BAD_EPSILONS)
def test_bad_epsilon(fn, epsilon):
    with pytest.raises(ValueError) as err:
        fn(epsilon, 10)
    msg = str(err.value)
    assert "epsilon (the per-step error rate)" in msg and "[0, 1]" in msg and f"got {epsilon!r}" in msg


@pytest.mark.parametrize("fn", FUNCTIONS, ids=["expected", "naive", "bound", "simulate"])
@pytest.mark.parametrize("horizon", BAD_HORIZONS)
def test_bad_horizon(fn, horizon):
    with pytest.raises(ValueError) as err:
        fn(0.1, horizon)
    msg = str(err.value)
    assert "horizon must be a positive integer" in msg and f"got {horizon!r}" in msg


@pytest.mark.parametrize("fn", [expected_cliff_cost, naive_cost, bc_bound])
def test_bad_entries_inside_arrays(fn):
    with pytest.raises(ValueError, match="horizon must be a positive integer.*got 0"):
        fn(0.1, [10, 0, 5])
    with pytest.raises(ValueError, match=r"epsilon \(the per-step error rate\) must be in \[0, 1\]; got 1.5"):
        fn([0.1, 1.5], 10)

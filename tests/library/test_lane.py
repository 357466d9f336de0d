"""The lane-keeping world (lecture5.lane): the road's yaw, the expert, one step, demonstrations, the band,
and the lane's one policy type."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lecture5 as l5
from lecture5.lane import LanePolicy


# --- the dynamics and the expert -------------------------------------------------------------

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


def test_off_lane_states_lie_beyond_the_edge():
    s = l5.lane.off_lane_states(4, 0.6, 0.9)
    np.testing.assert_allclose(s, [[0.6, 0.0], [0.7, 0.0], [0.8, 0.0], [0.9, 0.0]])


def test_lane_advance_is_lane_steps_arithmetic():
    S = np.array([[0.2, 0.05], [-0.9, 0.1], [1.3, -0.2]])
    a = np.array([0.1, -0.4, 0.7])
    y, th = l5.lane.lane_advance(S[:, 0], S[:, 1], a)
    np.testing.assert_array_equal(np.column_stack([y, th]), l5.lane_step(S, a))


def test_band_literals_and_errors():
    assert l5.lane.demonstrated_band(l5.Demos(np.array([[-0.2, 0.0], [0.3, 0.1]]), np.zeros(2))) == (-0.2, 0.3)
    with pytest.raises(ValueError, match="at least one state"):
        l5.lane.demonstrated_band(l5.Demos(np.zeros((0, 2)), np.zeros(0)))
    assert l5.lane.check_band([-0.5, 0.5]) == (-0.5, 0.5)
    with pytest.raises(ValueError, match="low <= high"):
        l5.lane.check_band((0.5, -0.5))


# --- one policy type --------------------------------------------------------------------------

STATES = np.array([[0.0, 0.0], [0.3, -0.1], [1.0, 0.0], [-1.4, 0.2], [2.5, 0.3]])


def test_the_expert_policy_is_the_expert_bit_for_bit():
    np.testing.assert_array_equal(LanePolicy.expert()(STATES), l5.expert_action(STATES))
    assert LanePolicy.expert().weights == (-l5.lane.K_OFFSET, -l5.lane.K_HEADING, 0.0)
    assert LanePolicy.expert().cancels_road and LanePolicy.expert() == LanePolicy.expert()


def test_a_linear_clone_is_phi_times_w():
    w = np.array([-0.4, -2.8, -0.3])
    np.testing.assert_allclose(LanePolicy.linear(w)(STATES), l5.lane_features(STATES) @ w, atol=1e-15)
    np.testing.assert_allclose(LanePolicy.linear(l5.lane.EXPERT_GAINS)(STATES), l5.lane.lane_rule(STATES),
                               atol=1e-15)
    assert LanePolicy.linear(w).weights == (-0.4, -2.8, -0.3)   # plain floats: hashable, comparable
    assert hash(LanePolicy.linear(w)) == hash(LanePolicy.linear(list(w)))


def test_a_rule_policy_calls_its_rule_on_rows_of_states():
    seen = []
    p = LanePolicy.from_rule(lambda S: seen.append(S.shape) or -S[:, 0])
    np.testing.assert_array_equal(p(STATES), -STATES[:, 0])
    assert seen == [(5, 2)]


def test_steer_works_on_floats_and_arrays_alike():
    for p in (LanePolicy.expert(), LanePolicy.linear([-0.4, -2.8, -0.3])):
        floats = [p.steer(float(y), float(th)) for y, th in STATES]
        np.testing.assert_array_equal(floats, p.steer(STATES[:, 0], STATES[:, 1]))


@pytest.mark.parametrize("make, words", [
    (lambda: LanePolicy.linear(np.ones(2)), "3 finite weights"),
    (lambda: LanePolicy.linear([0.0, np.nan, 0.0]), "3 finite weights"),
    (lambda: LanePolicy.from_rule("expert"), "callable"),
    (lambda: LanePolicy(rule=3), "callable"),
])
def test_policy_errors_name_what_was_expected(make, words):
    with pytest.raises(ValueError, match=words):
        make()


# --- the layering of the lane's three modules -------------------------------------------------

def _domain_imports(module: str) -> set:
    """The lecture5 modules a domain module imports (relative imports resolved)."""
    import ast
    from pathlib import Path
    tree = ast.parse((Path(l5.__file__).parent / f"{module}.py").read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            out.update([node.module] if node.module else [a.name for a in node.names])
    return out


def test_lane_then_cliffwalk_then_dagger_without_back_edges():
    """docs/architecture.md: lane builds on cloning; cliffwalk on lane; dagger on cliffwalk and cloning."""
    assert _domain_imports("lane") <= {"cloning", "_validate"}
    assert _domain_imports("cliffwalk") <= {"lane", "cloning", "_validate"}
    assert _domain_imports("dagger") <= {"cliffwalk", "lane", "cloning", "_validate"}
    assert "lane" not in _domain_imports("cloning")


def test_expert_demos_take_another_expert():
    rng = np.random.default_rng(3)
    demos = l5.lane.expert_demos(n_episodes=3, horizon=10, noise=0.0, rng=rng, expert=l5.lane.lane_rule)
    np.testing.assert_allclose(demos.actions, l5.lane.lane_rule(demos.states))
    # the default expert is unchanged: same draws, same demonstrations as before
    a = l5.lane.expert_demos(n_episodes=3, horizon=10, rng=np.random.default_rng(4))
    b = l5.lane.expert_demos(n_episodes=3, horizon=10, rng=np.random.default_rng(4), expert=None)
    np.testing.assert_array_equal(a.states, b.states)

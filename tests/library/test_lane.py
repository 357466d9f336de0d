"""Simulation 5, the cliff walk (lecture5.lane): the clone's own closed loop, statistically."""

import numpy as np
import pytest

import lecture5 as l5


@pytest.fixture(scope="module")
def world():
    return l5.lane.make_world(0)


def test_world_fits_both_clones_with_fit_bc_on_the_right_data(world):
    assert np.abs(world.demos.offsets).max() <= l5.lane.LANE_HALF_WIDTH
    assert world.band == (world.demos.offsets.min(), world.demos.offsets.max())
    np.testing.assert_allclose(world.w_clone, l5.fit_bc(world.demos.features, world.demos.actions))
    np.testing.assert_allclose(world.w_recovery,
                               l5.fit_bc(world.recovery_demos.features, world.recovery_demos.actions))
    assert np.abs(world.recovery_demos.offsets).max() > l5.lane.LANE_HALF_WIDTH


def test_kick_schedule_values_and_rate():
    k = l5.lane.kick_schedule(0.1, 200, n_episodes=100, rng=np.random.default_rng(0))
    assert k.shape == (100, 200)
    assert set(np.unique(k).tolist()) <= {-l5.lane.KICK_SIZE, 0.0, l5.lane.KICK_SIZE}
    rate = np.mean(k != 0)
    assert abs(rate - 0.1) < 4 * np.sqrt(0.1 * 0.9 / k.size)
    assert abs(np.mean(np.sign(k[k != 0]))) < 0.1   # kicks go both ways


def test_kicks_of_a_larger_epsilon_contain_those_of_a_smaller_one():
    small = l5.lane.kick_schedule(0.05, 300, rng=np.random.default_rng(9))
    large = l5.lane.kick_schedule(0.2, 300, rng=np.random.default_rng(9))
    assert np.all(large[small != 0] == small[small != 0])
    assert np.sum(large != 0) > np.sum(small != 0)


def test_no_kicks_no_drift(world):
    for policy in ("clone", "recovery", "expert"):
        ep = l5.lane.run_episode(world, 0.0, seed=0, policy=policy)
        assert ep.first_exit is None and ep.steps_in_band == l5.lane.HORIZON


def test_a_crash_freezes_the_state():
    kicks = np.zeros(60)
    kicks[:3] = l5.lane.KICK_SIZE
    y, th = l5.lane.rollout_offsets(np.array([-0.4, -2.8, -0.3]), kicks)   # the expert's lane rule, no shoulder term
    crash = int(np.flatnonzero(np.abs(y) > l5.lane.CLIFF_OFFSET)[0])
    assert np.all(y[crash:] == y[crash]) and np.all(th[crash:] == th[crash])


def test_the_drift_comes_from_extrapolating_the_lane_rule():
    """Even the expert's own lane rule, copied perfectly, falls off once kicked out of the lane."""
    kicks = l5.lane.kick_schedule(0.05, 200, n_episodes=200, rng=np.random.default_rng(1))
    perfect_copy, _ = l5.lane.rollout_offsets(l5.lane.EXPERT_GAINS, kicks)
    expert, _ = l5.lane.rollout_offsets("expert", kicks)
    assert np.mean(np.abs(perfect_copy[:, -1]) > l5.lane.CLIFF_OFFSET) > 0.3
    assert np.all(np.abs(expert) <= l5.lane.CLIFF_OFFSET)   # the same kicks never push the expert off the road


def test_path_is_the_clones_closed_loop(world):
    """run_episode is exactly s_{t+1} = lane_step(s_t, π(s_t) + k_t), step by step."""
    ep = l5.lane.run_episode(world, 0.1, seed=4)
    s = np.zeros((1, 2))
    for t in range(30):
        s = l5.lane_step(s, l5.lane_features(s) @ world.w_clone + ep.kicks[t])
        assert s[0, 0] == pytest.approx(ep.offsets[t + 1], abs=1e-12)


def test_episodes_are_reproducible_per_seed(world):
    a, b = l5.lane.run_episode(world, 0.1, seed=7), l5.lane.run_episode(world, 0.1, seed=7)
    c = l5.lane.run_episode(world, 0.1, seed=8)
    np.testing.assert_array_equal(a.offsets, b.offsets)
    assert not np.array_equal(a.offsets, c.offsets)
    with pytest.raises(ValueError, match="policy must be one of"):
        l5.lane.run_episode(world, 0.1, policy="dagger")


def test_clone_leaves_the_band_more_often_at_high_epsilon(world):
    cmp = l5.lane.compare_recovery(world, epsilons=(0.01, 0.1), n_episodes=200, seed=11)
    low, high = cmp.mean["clone"]
    assert low - high > 10 * np.hypot(*cmp.sem["clone"])
    assert cmp.left_band["clone"][1] > cmp.left_band["clone"][0] + 0.5
    # and falling off the road, not just grazing the band's edge
    kicks_lo = l5.lane.kick_schedule(0.01, 200, 200, rng=np.random.default_rng(11))
    kicks_hi = l5.lane.kick_schedule(0.1, 200, 200, rng=np.random.default_rng(11))
    fell = [np.mean(np.abs(l5.lane.rollout_offsets(world.w_clone, k)[0][:, -1]) > l5.lane.CLIFF_OFFSET)
            for k in (kicks_lo, kicks_hi)]
    assert fell[1] > fell[0] + 0.5


@pytest.mark.parametrize("epsilon", [0.02, 0.05, 0.1])
def test_demos_with_recoveries_keep_the_clone_in_the_band_longer(world, epsilon):
    cmp = l5.lane.compare_recovery(world, epsilons=(epsilon,), n_episodes=200, seed=3)
    gain = cmp.mean["recovery"][0] - cmp.mean["clone"][0]
    assert gain > 5 * np.hypot(cmp.sem["recovery"][0], cmp.sem["clone"][0])
    assert gain > 10   # steps of 200: noticeably, not marginally


def test_recovery_advantage_holds_on_fresh_demonstrations():
    """Not an accident of one data set: another demo seed, another kick seed."""
    other = l5.lane.make_world(5)
    cmp = l5.lane.compare_recovery(other, epsilons=(0.05,), n_episodes=200, seed=21)
    assert cmp.mean["recovery"][0] > cmp.mean["clone"][0] + 30


def test_fraction_outside_and_steps_in_band_literals():
    assert l5.lane.fraction_outside([0.0, 0.5, 0.51, -0.6], (-0.5, 0.5)) == 0.5
    assert l5.lane.steps_in_band([[0.0, 0.1, 0.7], [0.0, -0.6, -0.1]], (-0.5, 0.5)).tolist() == [1, 1]
    with pytest.raises(ValueError, match="low <= high"):
        l5.lane.fraction_outside([0.0], (0.5, -0.5))
    with pytest.raises(ValueError, match="at least one"):
        l5.lane.fraction_outside([], (-0.5, 0.5))


def test_episode_properties():
    y = np.array([0.0, 0.2, 0.6, 1.0, 2.5, 2.5])
    ep = l5.lane.Episode(offsets=y, headings=np.zeros(6), kicks=np.array([1.5, 0, 0, 0, 0]), band=(-0.5, 0.5))
    assert ep.first_exit == 2 and ep.fell_off == 4 and ep.steps_in_band == 1
    assert ep.fraction_outside == pytest.approx(4 / 5)
    np.testing.assert_allclose(ep.distance, np.arange(6.0))


def test_comparison_table_lists_every_epsilon(world):
    cmp = l5.lane.compare_recovery(world, epsilons=(0.02, 0.2), n_episodes=20)
    text = cmp.table()
    assert "0.02" in text and "0.20" in text and "with recoveries" in text
    assert cmp.mean["expert"].shape == (2,)


def test_invalid_inputs_raise_value_errors(world):
    with pytest.raises(ValueError, match="epsilon"):
        l5.lane.kick_schedule(1.5)
    with pytest.raises(ValueError, match="3 weights"):
        l5.lane.rollout_offsets(np.ones(2), np.zeros(5))
    with pytest.raises(ValueError, match="at least one state"):
        l5.lane.demonstrated_band(l5.Demos(np.zeros((0, 2)), np.zeros(0)))


def test_single_episode_loop_agrees_with_the_batched_loop(world):
    kicks = np.array([l5.lane.kick_schedule(0.1, 200, rng=np.random.default_rng(s)) for s in range(30)])
    for policy in (world.w_clone, world.w_recovery, "expert"):
        batch, _ = l5.lane.rollout_offsets(policy, kicks)
        single = np.array([l5.lane.rollout_offsets(policy, k)[0] for k in kicks])
        np.testing.assert_allclose(single, batch, atol=1e-9)


def test_callable_policy_matches_weights(world):
    kicks = l5.lane.kick_schedule(0.1, 50, rng=np.random.default_rng(2))
    by_weights, _ = l5.lane.rollout_offsets(world.w_clone, kicks)
    by_callable, _ = l5.lane.rollout_offsets(lambda S: l5.lane_features(S) @ world.w_clone, kicks)
    np.testing.assert_allclose(by_callable, by_weights, atol=1e-12)


# -- the two meanings of ε, and the clone's failure with a linear expert (chapter 10) ---------

def test_mistake_rate_is_zero_for_the_expert_and_without_kicks(world):
    assert l5.lane.mistake_rate("expert", 0.1, n_episodes=50) == 0.0
    # without kicks the expert never leaves the lane, where the clone copies it to within its wobble
    assert l5.lane.mistake_rate(world.w_clone, 0.0, n_episodes=20) == 0.0


def test_mistake_rate_counts_the_clones_disagreements_on_the_experts_kicked_states(world):
    eps, n = 0.05, 300
    rate = l5.lane.mistake_rate(world.w_clone, eps, n_episodes=n)
    # the same states, by hand: the expert's s_0..s_(H-1) under the same kicks
    kicks = l5.lane.kick_schedule(eps, l5.lane.HORIZON, n, rng=np.random.default_rng(0))
    y, th = l5.lane.rollout_offsets("expert", kicks)
    S = np.column_stack([y[:, :-1].ravel(), th[:, :-1].ravel()])
    gap = np.abs(l5.lane_features(S) @ world.w_clone - l5.expert_action(S))
    assert rate == pytest.approx(np.mean(gap > l5.lane.MISTAKE_TOL))
    # the clone's mistakes sit beyond the lane edge, where the expert cancels the shoulder's push
    beyond = np.abs(S[:, 0]) > l5.lane.LANE_HALF_WIDTH
    assert 0 < rate <= np.mean(beyond)
    assert np.all(gap[~beyond] <= l5.lane.MISTAKE_TOL)
    # a looser tolerance counts fewer mistakes, and the rate is not the kick rate
    assert l5.lane.mistake_rate(world.w_clone, eps, tol=0.5, n_episodes=n) < rate
    assert rate != eps


def test_mistake_rate_rejects_a_tolerance_that_is_not_positive(world):
    with pytest.raises(ValueError, match="tol"):
        l5.lane.mistake_rate(world.w_clone, 0.05, tol=0.0, n_episodes=5)


def test_expert_demos_take_another_expert():
    rng = np.random.default_rng(3)
    demos = l5.lane.expert_demos(n_episodes=3, horizon=10, noise=0.0, rng=rng, expert=l5.lane.lane_rule)
    np.testing.assert_allclose(demos.actions, l5.lane.lane_rule(demos.states))
    # the default expert is unchanged: same draws, same demonstrations as before
    a = l5.lane.expert_demos(n_episodes=3, horizon=10, rng=np.random.default_rng(4))
    b = l5.lane.expert_demos(n_episodes=3, horizon=10, rng=np.random.default_rng(4), expert=None)
    np.testing.assert_array_equal(a.states, b.states)


def test_with_a_linear_expert_none_of_the_clones_failure_remains():
    swap = l5.lane.swap_in_linear_expert(0.05, n_episodes=300)
    # the linear clone recovers its expert's weights from in-lane data alone
    np.testing.assert_allclose(swap.weights["linear"], l5.lane.LINEAR_EXPERT_GAINS, atol=0.01)
    # the lane expert's clone fails badly; the linear expert's clone does as well as its expert
    assert swap.extra("kinked") > 30 and swap.extra("kinked", "off_road") > 0.3
    assert abs(swap.extra("linear")) < 0.5 and swap.extra("linear", "off_road") == 0.0
    assert abs(swap.remaining()) < 0.01
    assert "linear expert" in swap.table()
    # the linear expert itself keeps the road under the same kicks
    assert swap.off_road["linear"]["expert"] == 0.0


def test_the_lane_experts_rows_repeat_chapter_10s_comparison():
    swap = l5.lane.swap_in_linear_expert(0.05, n_episodes=200)
    costs = l5.lane.compare_learners(0.05, n_rounds=1, n_episodes=200)
    i = costs.index(l5.lane.HORIZON)
    assert swap.outside["kinked"]["clone"] == costs.mean("clone")[i]
    assert swap.outside["kinked"]["expert"] == costs.mean("expert")[i]


def test_steered_from_marks_the_states_a_dagger_round_labels(world):
    kicks = np.array([[1.5, 1.5, 1.5] + [0.0] * 7])
    y, th = l5.lane.rollout_offsets(world.w_clone, kicks)
    rows = l5.lane.steered_from(y[0]).splitlines()[1:]
    kept = [r for r in rows if r.endswith("kept")]
    # the same count as the states the library's own round appends
    _, S, _ = l5.lane.dagger_round(world.w_clone, np.zeros((0, 2)), np.zeros(0), kicks)
    assert len(kept) == len(S) and len(rows) == kicks.shape[1] + 1
    assert "ditch" in rows[-2] and "s_H" in rows[-1]
    with pytest.raises(ValueError):
        l5.lane.steered_from([0.0])

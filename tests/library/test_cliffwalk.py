"""Simulation 5, the cliff walk (lecture5.cliffwalk): the clone's own closed loop, statistically."""

import numpy as np
import pytest

import lecture5 as l5
from lecture5 import cliffwalk as cw
from lecture5.lane import LanePolicy


@pytest.fixture(scope="module")
def world():
    return cw.make_world(0)


def test_world_fits_both_clones_with_fit_bc_on_the_right_data(world):
    assert np.abs(world.demos.offsets).max() <= l5.lane.LANE_HALF_WIDTH
    assert world.band == (world.demos.offsets.min(), world.demos.offsets.max())
    np.testing.assert_allclose(world.w_clone, l5.fit_bc(world.demos.features, world.demos.actions))
    np.testing.assert_allclose(world.w_recovery,
                               l5.fit_bc(world.recovery_demos.features, world.recovery_demos.actions))
    assert np.abs(world.recovery_demos.offsets).max() > l5.lane.LANE_HALF_WIDTH


def test_kick_schedule_values_and_rate():
    k = cw.kick_schedule(0.1, 200, n_episodes=100, rng=np.random.default_rng(0))
    assert k.shape == (100, 200)
    assert set(np.unique(k).tolist()) <= {-cw.KICK_SIZE, 0.0, cw.KICK_SIZE}
    rate = np.mean(k != 0)
    assert abs(rate - 0.1) < 4 * np.sqrt(0.1 * 0.9 / k.size)
    assert abs(np.mean(np.sign(k[k != 0]))) < 0.1   # kicks go both ways


def test_kicks_of_a_larger_epsilon_contain_those_of_a_smaller_one():
    small = cw.kick_schedule(0.05, 300, rng=np.random.default_rng(9))
    large = cw.kick_schedule(0.2, 300, rng=np.random.default_rng(9))
    assert np.all(large[small != 0] == small[small != 0])
    assert np.sum(large != 0) > np.sum(small != 0)


def test_no_kicks_no_drift(world):
    for policy in ("clone", "recovery", "expert"):
        ep = cw.run_episode(world, 0.0, seed=0, policy=policy)
        assert ep.first_exit is None and ep.steps_in_band == l5.lane.HORIZON


def test_a_crash_freezes_the_state():
    kicks = np.zeros(60)
    kicks[:3] = cw.KICK_SIZE
    y, th = cw.rollout_offsets(LanePolicy.linear([-0.4, -2.8, -0.3]), kicks)   # the expert's lane rule, no shoulder term
    crash = int(np.flatnonzero(np.abs(y) > l5.lane.CLIFF_OFFSET)[0])
    assert np.all(y[crash:] == y[crash]) and np.all(th[crash:] == th[crash])


def test_the_drift_comes_from_extrapolating_the_lane_rule():
    """Even the expert's own lane rule, copied perfectly, falls off once kicked out of the lane."""
    kicks = cw.kick_schedule(0.05, 200, n_episodes=200, rng=np.random.default_rng(1))
    perfect_copy, _ = cw.rollout_offsets(LanePolicy.linear(l5.lane.EXPERT_GAINS), kicks)
    expert, _ = cw.rollout_offsets(LanePolicy.expert(), kicks)
    assert np.mean(np.abs(perfect_copy[:, -1]) > l5.lane.CLIFF_OFFSET) > 0.3
    assert np.all(np.abs(expert) <= l5.lane.CLIFF_OFFSET)   # the same kicks never push the expert off the road


def test_path_is_the_clones_closed_loop(world):
    """run_episode is exactly s_{t+1} = lane_step(s_t, π(s_t) + k_t), step by step."""
    ep = cw.run_episode(world, 0.1, seed=4)
    s = np.zeros((1, 2))
    for t in range(30):
        s = l5.lane_step(s, l5.lane_features(s) @ world.w_clone + ep.kicks[t])
        assert s[0, 0] == pytest.approx(ep.offsets[t + 1], abs=1e-12)


def test_episodes_are_reproducible_per_seed(world):
    a, b = cw.run_episode(world, 0.1, seed=7), cw.run_episode(world, 0.1, seed=7)
    c = cw.run_episode(world, 0.1, seed=8)
    np.testing.assert_array_equal(a.offsets, b.offsets)
    assert not np.array_equal(a.offsets, c.offsets)
    with pytest.raises(ValueError, match="policy must be one of"):
        cw.run_episode(world, 0.1, policy="dagger")


def test_clone_leaves_the_band_more_often_at_high_epsilon(world):
    cmp = cw.compare_recovery(world, epsilons=(0.01, 0.1), n_episodes=200, seed=11)
    low, high = cmp.mean["clone"]
    assert low - high > 10 * np.hypot(*cmp.sem["clone"])
    assert cmp.left_band["clone"][1] > cmp.left_band["clone"][0] + 0.5
    # and falling off the road, not just grazing the band's edge
    kicks_lo = cw.kick_schedule(0.01, 200, 200, rng=np.random.default_rng(11))
    kicks_hi = cw.kick_schedule(0.1, 200, 200, rng=np.random.default_rng(11))
    fell = [np.mean(np.abs(cw.rollout_offsets(LanePolicy.linear(world.w_clone), k)[0][:, -1]) > l5.lane.CLIFF_OFFSET)
            for k in (kicks_lo, kicks_hi)]
    assert fell[1] > fell[0] + 0.5


@pytest.mark.parametrize("epsilon", [0.02, 0.05, 0.1])
def test_demos_with_recoveries_keep_the_clone_in_the_band_longer(world, epsilon):
    cmp = cw.compare_recovery(world, epsilons=(epsilon,), n_episodes=200, seed=3)
    gain = cmp.mean["recovery"][0] - cmp.mean["clone"][0]
    assert gain > 5 * np.hypot(cmp.sem["recovery"][0], cmp.sem["clone"][0])
    assert gain > 10   # steps of 200: noticeably, not marginally


def test_recovery_advantage_holds_on_fresh_demonstrations():
    """Not an accident of one data set: another demo seed, another kick seed."""
    other = cw.make_world(5)
    cmp = cw.compare_recovery(other, epsilons=(0.05,), n_episodes=200, seed=21)
    assert cmp.mean["recovery"][0] > cmp.mean["clone"][0] + 30


def test_fraction_outside_and_steps_in_band_literals():
    assert cw.fraction_outside([0.0, 0.5, 0.51, -0.6], (-0.5, 0.5)) == 0.5
    assert cw.steps_in_band([[0.0, 0.1, 0.7], [0.0, -0.6, -0.1]], (-0.5, 0.5)).tolist() == [1, 1]
    with pytest.raises(ValueError, match="low <= high"):
        cw.fraction_outside([0.0], (0.5, -0.5))
    with pytest.raises(ValueError, match="at least one"):
        cw.fraction_outside([], (-0.5, 0.5))


def test_episode_properties():
    y = np.array([0.0, 0.2, 0.6, 1.0, 2.5, 2.5])
    ep = cw.Episode(offsets=y, headings=np.zeros(6), kicks=np.array([1.5, 0, 0, 0, 0]), band=(-0.5, 0.5))
    assert ep.first_exit == 2 and ep.fell_off == 4 and ep.steps_in_band == 1
    assert ep.fraction_outside == pytest.approx(4 / 5)
    np.testing.assert_allclose(ep.distance, np.arange(6.0))


def test_comparison_table_lists_every_epsilon(world):
    cmp = cw.compare_recovery(world, epsilons=(0.02, 0.2), n_episodes=20)
    text = cmp.table()
    assert "0.02" in text and "0.20" in text and "with recoveries" in text
    assert cmp.mean["expert"].shape == (2,)


def test_invalid_inputs_raise_value_errors(world):
    with pytest.raises(ValueError, match="epsilon"):
        cw.kick_schedule(1.5)
    with pytest.raises(ValueError, match="3 finite weights"):
        cw.rollout_offsets(LanePolicy.linear(np.ones(2)), np.zeros(5))
    with pytest.raises(ValueError, match=r"shape \(H,\) or \(n, H\)"):
        cw.rollout_offsets(LanePolicy.expert(), np.zeros((2, 3, 4)))
    with pytest.raises(ValueError, match="one row per episode"):
        cw.rollout_many([LanePolicy.expert()], np.zeros(5))
    with pytest.raises(ValueError, match="at least one policy"):
        cw.rollout_many([], np.zeros((2, 5)))


@pytest.mark.parametrize("not_a_policy", ["expert", np.array([-0.4, -2.8, -0.3]), lambda S: S[:, 0]])
def test_the_loop_takes_only_a_lane_policy(not_a_policy):
    """No decoding of strings, bare weights or callables: the error says which constructor to use."""
    with pytest.raises(TypeError, match=r"LanePolicy\.linear\(w\)"):
        cw.rollout_offsets(not_a_policy, np.zeros(5))
    with pytest.raises(TypeError, match="LanePolicy"):
        cw.rollout_many([LanePolicy.expert(), not_a_policy], np.zeros((1, 5)))


def test_one_episode_is_the_batched_loop_bit_for_bit(world):
    kicks = np.array([cw.kick_schedule(0.1, 200, rng=np.random.default_rng(s)) for s in range(30)])
    for policy in world.policies.values():
        batch, batch_th = cw.rollout_offsets(policy, kicks)
        single = np.array([cw.rollout_offsets(policy, k)[0] for k in kicks])
        np.testing.assert_array_equal(single, batch)
        assert batch.shape == batch_th.shape == (30, 201)


def test_several_policies_in_one_batch_are_each_alone_bit_for_bit(world):
    kicks = cw.kick_schedule(0.1, 120, 30, rng=np.random.default_rng(4))
    policies = [world.policy("clone"), LanePolicy.expert(), world.policy("recovery"),
                LanePolicy.from_rule(lambda S: l5.lane_features(S) @ world.w_clone)]
    ys, ths = cw.rollout_many(policies, kicks)
    assert ys.shape == ths.shape == (4, 30, 121)
    for p, y, th in zip(policies, ys, ths):
        y_alone, th_alone = cw.rollout_offsets(p, kicks)
        np.testing.assert_array_equal(y, y_alone)
        np.testing.assert_array_equal(th, th_alone)


def test_rule_policy_matches_weights(world):
    kicks = cw.kick_schedule(0.1, 50, rng=np.random.default_rng(2))
    by_weights, _ = cw.rollout_offsets(world.policy("clone"), kicks)
    by_rule, _ = cw.rollout_offsets(LanePolicy.from_rule(lambda S: l5.lane_features(S) @ world.w_clone), kicks)
    np.testing.assert_allclose(by_rule, by_weights, atol=1e-12)


def test_the_closed_loop_of_chapter_7_is_unchanged(world):
    """The checksum chapter 7's hidden test pins: the clean clone's first episode at ε = 0.1, seed 0."""
    kicks = cw.kick_schedule(0.1, rng=np.random.default_rng(0))
    y, _ = cw.rollout_offsets(world.policy("clone"), kicks)
    assert abs(sum(y[1:].tolist()) - 339.6482814902662) < 1e-6


def test_run_episodes_share_the_kicks_of_run_episode(world):
    both = cw.run_episodes(world.policies, 0.05, seed=2, band=world.band)
    assert list(both) == ["clone", "recovery", "expert"]
    for name, ep in both.items():
        alone = cw.run_episode(world, 0.05, seed=2, policy=name)
        np.testing.assert_array_equal(ep.offsets, alone.offsets)
        np.testing.assert_array_equal(ep.kicks, alone.kicks)
        assert ep.band == world.band


def test_world_policies_by_name(world):
    assert world.policy("clone").weights == tuple(world.w_clone.tolist())
    assert world.policy("expert") == LanePolicy.expert()
    with pytest.raises(ValueError, match="policy must be one of"):
        world.policy("dagger")

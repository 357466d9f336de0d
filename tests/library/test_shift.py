"""Distribution shift in the lane world (lecture5.shift): the clone's own mistake rate on d_π*, which
states a DAgger round labels, and the clone's failure with a linear expert in the kinked one's place."""

from __future__ import annotations

import numpy as np
import pytest

import lecture5 as l5


@pytest.fixture(scope="module")
def world():
    return l5.cliffwalk.make_world(0)


# -- the two meanings of ε, and the clone's failure with a linear expert (chapter 9) ---------

def test_mistake_rate_is_zero_for_the_expert_and_without_kicks(world):
    assert l5.shift.mistake_rate(l5.LanePolicy.expert(), 0.1, n_episodes=50) == 0.0
    # without kicks the expert never leaves the lane, where the clone copies it to within its wobble
    assert l5.shift.mistake_rate(l5.LanePolicy.linear(world.w_clone), 0.0, n_episodes=20) == 0.0


def test_mistake_rate_counts_the_clones_disagreements_on_the_experts_kicked_states(world):
    eps, n = 0.05, 300
    rate = l5.shift.mistake_rate(l5.LanePolicy.linear(world.w_clone), eps, n_episodes=n)
    # the same states, by hand: the expert's s_0..s_(H-1) under the same kicks
    kicks = l5.cliffwalk.kick_schedule(eps, l5.lane.HORIZON, n, rng=np.random.default_rng(0))
    y, th = l5.cliffwalk.rollout_offsets(l5.LanePolicy.expert(), kicks)
    S = np.column_stack([y[:, :-1].ravel(), th[:, :-1].ravel()])
    gap = np.abs(l5.lane_features(S) @ world.w_clone - l5.expert_action(S))
    assert rate == pytest.approx(np.mean(gap > l5.shift.MISTAKE_TOL))
    # the clone's mistakes sit beyond the lane edge, where the expert cancels the shoulder's push
    beyond = np.abs(S[:, 0]) > l5.lane.LANE_HALF_WIDTH
    assert 0 < rate <= np.mean(beyond)
    assert np.all(gap[~beyond] <= l5.shift.MISTAKE_TOL)
    # a looser tolerance counts fewer mistakes, and the rate is not the kick rate
    assert l5.shift.mistake_rate(l5.LanePolicy.linear(world.w_clone), eps, tol=0.5, n_episodes=n) < rate
    assert rate != eps


def test_mistake_rate_rejects_a_tolerance_that_is_not_positive(world):
    with pytest.raises(ValueError, match="tol"):
        l5.shift.mistake_rate(l5.LanePolicy.linear(world.w_clone), 0.05, tol=0.0, n_episodes=5)


def test_with_a_linear_expert_none_of_the_clones_failure_remains():
    swap = l5.shift.swap_in_linear_expert(0.05, n_episodes=300)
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
    swap = l5.shift.swap_in_linear_expert(0.05, n_episodes=200)
    costs = l5.dagger.compare_learners(0.05, n_rounds=1, n_episodes=200)
    i = costs.index(l5.lane.HORIZON)
    assert swap.outside["kinked"]["clone"] == costs.mean("clone")[i]
    assert swap.outside["kinked"]["expert"] == costs.mean("expert")[i]


def test_steered_from_marks_the_states_a_dagger_round_labels(world):
    kicks = np.array([[1.5, 1.5, 1.5] + [0.0] * 7])
    y, th = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(world.w_clone), kicks)
    rows = l5.shift.steered_from(y[0]).splitlines()[1:]
    kept = [r for r in rows if r.endswith("kept")]
    # the same count as the states the library's own round appends
    _, S, _ = l5.dagger.dagger_round(world.w_clone, np.zeros((0, 2)), np.zeros(0), kicks)
    assert len(kept) == len(S) and len(rows) == kicks.shape[1] + 1
    assert "ditch" in rows[-2] and "s_H" in rows[-1]
    with pytest.raises(ValueError):
        l5.shift.steered_from([0.0])

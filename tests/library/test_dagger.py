"""DAgger on the cliff walk (lecture5.dagger) and chapter 9's measurement of every learner's cost."""

import numpy as np
import pytest

import lecture5 as l5
from lecture5 import cliffwalk, dagger, lane
from lecture5.lane import LanePolicy

#: Chapter 9's headline, measured once with compare_learners(0.05) (evaluation seed 0, training seed 100):
#: DAgger after 5 rounds spends 74.6 fewer of the 200 steps outside the band than clean BC (paired SE 2.1),
#: and leaves the road in 61.8 percentage points fewer episodes (SE 1.5).
MEASURED_GAIN_STEPS, MEASURED_GAIN_STEPS_SE = 74.6, 2.1
MEASURED_GAIN_OFF_ROAD, MEASURED_GAIN_OFF_ROAD_SE = 0.618, 0.015


@pytest.fixture(scope="module")
def world():
    return cliffwalk.make_world(0)


@pytest.fixture(scope="module")
def run():
    return dagger.dagger(0.05, 4, rng=np.random.default_rng(3))


@pytest.fixture(scope="module")
def measured():
    return dagger.compare_learners(0.05)


def _on_road_states(w, kicks):
    """Computed here without the library's helper: every s_t, t < H, of each episode while |offset| <= 2."""
    y, th = cliffwalk.rollout_offsets(LanePolicy.linear(w), kicks)
    rows = []
    for ep_y, ep_th in zip(y, th):
        for t in range(kicks.shape[1]):
            if abs(ep_y[t]) <= lane.CLIFF_OFFSET:
                rows.append((ep_y[t], ep_th[t]))
    return np.array(rows).reshape(-1, 2)


# --- the algorithm -------------------------------------------------------------------------------

def test_round_zero_is_behaviour_cloning_on_the_clean_demos(world):
    run = dagger.dagger(0.05, 0, rng=np.random.default_rng(0))
    assert len(run.weights) == 1 and run.n_samples == (len(world.demos),)
    np.testing.assert_allclose(run.weights[0], world.w_clone, atol=1e-12)
    np.testing.assert_array_equal(run.states, world.demos.states)


def test_it_aggregates_and_never_replaces(run, world):
    n0 = len(world.demos)
    np.testing.assert_array_equal(run.states[:n0], world.demos.states)
    np.testing.assert_array_equal(run.actions[:n0], world.demos.actions)
    for i in range(1, run.n_rounds + 1):
        S, A = run.data(i)
        previous, _ = run.data(i - 1)
        np.testing.assert_array_equal(S[:len(previous)], previous)   # the old data set is still there
        # each round's clone is least squares on everything collected so far, not on the newest round only
        np.testing.assert_allclose(run.weights[i], l5.fit_bc(l5.lane_features(S), A), atol=1e-9)
        newest = slice(len(previous), len(S))
        only_new = l5.fit_bc(l5.lane_features(S[newest]), A[newest])
        assert not np.allclose(run.weights[i], only_new, atol=1e-3)


def test_the_data_grow_by_the_states_the_current_clone_visited(run):
    rng = np.random.default_rng(3)   # the run's generator, replayed: one kick schedule per round
    for i in range(1, run.n_rounds + 1):
        kicks = cliffwalk.kick_schedule(0.05, lane.HORIZON, dagger.DAGGER_EPISODES, rng=rng)
        visited = _on_road_states(run.weights[i - 1], kicks)
        S, A = run.data(i)
        assert run.n_samples[i] - run.n_samples[i - 1] == len(visited)
        new_states = S[run.n_samples[i - 1]:]
        np.testing.assert_allclose(new_states, visited, atol=1e-12)
        # labelled by the expert, which cancels the shoulder's push (not by the clone itself)
        np.testing.assert_allclose(A[run.n_samples[i - 1]:], l5.expert_action(visited), atol=1e-12)
        assert not np.allclose(A[run.n_samples[i - 1]:], l5.lane_features(visited) @ run.weights[i - 1])
    assert all(a < b for a, b in zip(run.n_samples, run.n_samples[1:]))


def test_rollouts_stop_labelling_once_the_car_has_left_the_road(world):
    kicks = np.full((3, 40), 1.5)       # always kicked left: the clean clone leaves the road early
    y, _ = cliffwalk.rollout_offsets(world.policy("clone"), kicks)
    assert (np.abs(y[:, -1]) > lane.CLIFF_OFFSET).all()
    _, S, _ = dagger.dagger_round(world.w_clone, np.zeros((0, 2)), np.zeros(0), kicks)
    assert len(S) == len(_on_road_states(world.w_clone, kicks)) < 3 * 40
    assert np.abs(S[:, 0]).max() <= lane.CLIFF_OFFSET


def test_it_is_reproducible_for_a_seed_and_not_across_seeds():
    a = dagger.dagger(0.1, 3, rng=np.random.default_rng(7))
    b = dagger.dagger(0.1, 3, rng=np.random.default_rng(7))
    c = dagger.dagger(0.1, 3, rng=np.random.default_rng(8))
    assert a.n_samples == b.n_samples
    for wa, wb in zip(a.weights, b.weights):
        np.testing.assert_array_equal(wa, wb)
    assert not np.allclose(a.weights[-1], c.weights[-1])


def test_the_rollouts_of_a_round_are_one_batch_of_episodes(world):
    kicks = cliffwalk.kick_schedule(0.1, 200, 6, rng=np.random.default_rng(2))
    _, together, _ = dagger.dagger_round(world.w_clone, world.demos.states, world.demos.actions, kicks)
    one_by_one = [dagger.dagger_round(world.w_clone, np.zeros((0, 2)), np.zeros(0), k[None, :])[1] for k in kicks]
    np.testing.assert_allclose(together[len(world.demos):], np.concatenate(one_by_one), atol=1e-9)


def test_labelling_with_the_clones_own_action_teaches_it_nothing(world):
    kicks = cliffwalk.kick_schedule(0.05, 200, 20, rng=np.random.default_rng(0))
    own = lambda S: l5.lane_features(S) @ world.w_clone   # noqa: E731
    w_own, _, _ = dagger.dagger_round(world.w_clone, world.demos.states, world.demos.actions, kicks, expert=own)
    w_expert, _, _ = dagger.dagger_round(world.w_clone, world.demos.states, world.demos.actions, kicks)
    np.testing.assert_allclose(w_own, world.w_clone, atol=1e-9)
    assert w_expert[0] < 2 * world.w_clone[0]   # the expert's labels ask for a much stronger offset gain


def test_a_linear_clone_cannot_fit_the_aggregated_expert_labels(run, world):
    # the clean demos are fit to the expert's action noise; the shoulder states DAgger adds are not
    assert run.fit_rmse[0] < 0.02
    assert min(run.fit_rmse[1:]) > 5 * run.fit_rmse[0]
    # and the clones never become the expert: off the lane they still under-steer
    off = lane.off_lane_states(10, 0.8, 1.8)
    for w in run.weights[1:]:
        assert np.all(l5.lane_features(off) @ w > l5.expert_action(off))


@pytest.mark.parametrize("kwargs, message", [
    ({"epsilon": 0.05, "n_rounds": -1}, "n_rounds must be a non-negative integer"),
    ({"epsilon": 1.5, "n_rounds": 2}, r"epsilon .* must be in \[0, 1\]"),
    ({"epsilon": -0.1, "n_rounds": 2}, r"epsilon .* must be in \[0, 1\]"),
    ({"epsilon": 0.05, "n_rounds": 2, "n_episodes": 0}, "n_episodes must be a positive integer"),
    ({"epsilon": 0.05, "n_rounds": 2, "demos": l5.Demos(np.zeros((0, 2)), np.zeros(0))}, "empty data set"),
])
def test_bad_arguments_raise_a_clear_value_error(kwargs, message):
    with pytest.raises(ValueError, match=message):
        dagger.dagger(**kwargs, rng=np.random.default_rng(0))


def test_dagger_round_checks_its_data(world):
    kicks = np.zeros((1, 5))
    with pytest.raises(ValueError, match="one action per state"):
        dagger.dagger_round(world.w_clone, world.demos.states, world.demos.actions[:-1], kicks)
    with pytest.raises(ValueError, match="one row per episode"):
        dagger.dagger_round(world.w_clone, world.demos.states, world.demos.actions, np.zeros(5))


# --- the measurement ------------------------------------------------------------------------------

def test_costs_are_counted_step_by_step(world):
    policies = {"clone": world.policy("clone"), "expert": LanePolicy.expert()}
    costs = dagger.learner_costs(policies, 0.1, horizons=(30, 120), band=world.band, n_episodes=50, seed=5)
    kicks = cliffwalk.kick_schedule(0.1, 120, 50, rng=np.random.default_rng(5))
    for name, policy in policies.items():
        y, _ = cliffwalk.rollout_offsets(policy, kicks)
        for j, h in enumerate((30, 120)):
            outside = [sum(1 for v in ep[1:h + 1] if v < world.band[0] or v > world.band[1]) for ep in y]
            fell = [any(abs(v) > lane.CLIFF_OFFSET for v in ep[1:h + 1]) for ep in y]
            assert costs.mean(name)[j] == pytest.approx(np.mean(outside))
            assert costs.mean(name, "off_road")[j] == pytest.approx(np.mean(fell))
            assert costs.sem(name)[j] == pytest.approx(np.std(outside, ddof=1) / np.sqrt(50))


def test_every_cost_grows_with_the_horizon_and_the_expert_never_leaves_the_road(measured):
    for name in measured.names:
        for cost in ("outside", "off_road"):
            assert np.all(np.diff(measured.mean(name, cost)) >= 0), (name, cost)
    assert measured.mean("expert", "off_road").max() == 0.0
    assert measured.horizons.tolist() == list(dagger.DAGGER_HORIZONS) and lane.HORIZON in measured.horizons


def test_dagger_beats_clean_bc_at_five_percent_by_the_measured_figure(measured):
    k = dagger.DAGGER_ROUNDS
    gain, se = measured.gain(f"dagger {k}")
    assert gain == pytest.approx(MEASURED_GAIN_STEPS, abs=0.05)
    assert se == pytest.approx(MEASURED_GAIN_STEPS_SE, abs=0.05)
    p_gain, p_se = measured.gain(f"dagger {k}", cost="off_road")
    assert p_gain == pytest.approx(MEASURED_GAIN_OFF_ROAD, abs=5e-4)
    assert p_se == pytest.approx(MEASURED_GAIN_OFF_ROAD_SE, abs=5e-4)
    # An independent measurement (other kicks, same trained clones) agrees within 4 standard errors of the
    # difference of two independent estimates; and the gain is far beyond its own noise.
    other = dagger.compare_learners(0.05, seed=1)
    gain_1, se_1 = other.gain(f"dagger {k}")
    assert abs(gain_1 - gain) < 4 * np.hypot(se, se_1)
    assert gain_1 > 20 * se_1
    p_gain_1, p_se_1 = other.gain(f"dagger {k}", cost="off_road")
    assert abs(p_gain_1 - p_gain) < 4 * np.hypot(p_se, p_se_1)


def test_paired_standard_errors_are_no_larger_than_independent_ones(measured):
    _, paired = measured.gain("dagger 1")
    i = measured.index(lane.HORIZON)
    independent = np.hypot(measured.sem("clone")[i], measured.sem("dagger 1")[i])
    assert paired <= independent * 1.01


def test_where_each_learner_sits_between_eps_h_and_eps_h_squared(measured):
    # chapter 9 says: the expert pays about linearly in H (each kick costs a few steps outside the band),
    # clean BC much faster than linearly, DAgger in between, and closer to linear than BC
    assert 0.9 < measured.growth("expert", 50, 400) < 1.3
    assert measured.growth("clone", 25, 100) > 1.7
    for k in range(1, dagger.DAGGER_ROUNDS + 1):
        assert 1.0 < measured.growth(f"dagger {k}", 50, 400) < measured.growth("clone", 50, 400)


def test_the_table_names_every_learner_and_both_costs(measured):
    text = measured.table()
    assert "P(leave the road)" in text and "steps outside the band" in text
    for name in measured.names:
        assert dagger.learner_label(name) in text
    with pytest.raises(ValueError, match="was not measured"):
        measured.table(123)


def test_what_chapter_9_says_about_the_measurement(measured):
    """The notebook's prose reads these off the measurement; they must stay true."""
    i = measured.index(lane.HORIZON)
    rounds = [f"dagger {k}" for k in range(1, dagger.DAGGER_ROUNDS + 1)]
    at_h = {name: measured.mean(name)[i] for name in measured.names}
    off = {name: measured.mean(name, "off_road")[i] for name in measured.names}
    assert min(rounds, key=at_h.get) == "dagger 1"                       # the first round is the best
    assert all(at_h[r] < at_h["expert"] for r in rounds)                  # below the expert, in the band
    assert all(off["clone"] > 10 * off[r] and at_h["clone"] > 10 * at_h[r] for r in rounds)  # an order of magnitude
    run = measured.run
    assert min(run.fit_rmse[1:]) > 10 * run.fit_rmse[0]                   # no linear clone fits the labels
    assert min(run.shoulder_gap()) > 0.5                                  # and all still under-steer at 1 m

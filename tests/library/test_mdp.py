"""TabularMDP construction and validation, the lecture's hallway, simple policies,
and the converter from Gymnasium's table format (a hand-written table here;
the real FrozenLake lives in test_frozenlake.py)."""

import numpy as np
import pytest

import lecture5 as l5
from lecture5.mdp import LEFT, RIGHT, STAY, TabularMDP, check_policy, hallway, stay_put, toward_dock
from hypothesis import given, settings
from hypothesis import strategies as st


def two_state(**kw):
    """State 0 --a0--> terminal state 1, paying 1."""
    return TabularMDP(P=[[[0.0, 1.0]], [[0.0, 1.0]]], R=[[1.0], [0.0]], terminal=[False, True], **kw)


# --------------------------------------------------------------------------- hallway semantics

def test_action_order_is_left_stay_right():
    assert (LEFT, STAY, RIGHT) == (0, 1, 2)
    assert l5.HALLWAY_ACTIONS == ("left", "stay", "right")
    assert hallway().action_names == ("left", "stay", "right")


@pytest.mark.parametrize("n_tiles", [2, 3, 6, 10])
def test_hallway_shapes_and_dock(n_tiles):
    mdp = hallway(n_tiles=n_tiles)
    assert mdp.P.shape == (n_tiles, 3, n_tiles)
    assert mdp.R.shape == (n_tiles, 3)
    assert (mdp.n_states, mdp.n_actions) == (n_tiles, 3)
    expected_terminal = np.zeros(n_tiles, dtype=bool)
    expected_terminal[-1] = True
    np.testing.assert_array_equal(mdp.terminal, expected_terminal)
    assert mdp.state_names[-1] == "DOCK"
    dock = n_tiles - 1
    np.testing.assert_array_equal(mdp.P[dock, :, dock], 1.0)  # absorbing


def test_three_tile_chain_is_a_b_dock():
    assert hallway(n_tiles=3).state_names == ("A", "B", "DOCK")


def test_hallway_moves_deterministically():
    mdp = hallway(n_tiles=6)
    for s in range(5):
        assert mdp.P[s, LEFT, max(s - 1, 0)] == 1.0
        assert mdp.P[s, STAY, s] == 1.0
        assert mdp.P[s, RIGHT, s + 1] == 1.0
    assert set(np.unique(mdp.P)) == {0.0, 1.0}


def test_hallway_rewards():
    mdp = hallway(n_tiles=6, step_cost=-0.1, dock_reward=1.0)
    # a move costs step_cost ...
    np.testing.assert_allclose(mdp.R[1:5, LEFT], -0.1)
    np.testing.assert_allclose(mdp.R[0:4, RIGHT], -0.1)
    # ... except the move that arrives at the dock
    assert mdp.R[4, RIGHT] == 1.0
    # staying is free: the myopic robot's freeze
    np.testing.assert_array_equal(mdp.R[:, STAY], 0.0)


def test_wall_bump_at_tile_zero_costs_a_step():
    mdp = hallway(n_tiles=4, step_cost=-0.25)
    assert mdp.P[0, LEFT, 0] == 1.0
    assert mdp.R[0, LEFT] == -0.25


def test_hallway_custom_costs_reach_the_values():
    mdp = hallway(n_tiles=3, step_cost=-1.0, dock_reward=5.0)
    np.testing.assert_allclose(l5.evaluate_exact(mdp, toward_dock(mdp), 0.5), [-1 + 0.5 * 5, 5, 0])


@pytest.mark.parametrize("bad", [1, 0, -2, 2.5, "6", True, None])
def test_hallway_rejects_bad_tile_counts(bad):
    with pytest.raises(ValueError, match=r"n_tiles must be an integer >= 2.*got"):
        hallway(n_tiles=bad)


def test_hallway_accepts_integer_valued_float():
    assert hallway(n_tiles=4.0).n_states == 4


# --------------------------------------------------------------------------- simple policies

def test_toward_dock_and_stay_put():
    mdp = hallway(n_tiles=4)
    np.testing.assert_array_equal(toward_dock(mdp), np.tile([0.0, 0.0, 1.0], (4, 1)))
    np.testing.assert_array_equal(stay_put(mdp), np.tile([0.0, 1.0, 0.0], (4, 1)))


def test_simple_policies_need_three_actions():
    with pytest.raises(ValueError, match="3 actions.*has 1"):
        toward_dock(two_state())


# --------------------------------------------------------------------------- validation

def test_valid_mdp_attributes():
    mdp = two_state(state_names=["start", "end"], action_names=["go"])
    assert (mdp.n_states, mdp.n_actions) == (2, 1)
    assert mdp.terminal.dtype == bool
    assert mdp.state_names == ("start", "end") and mdp.action_names == ("go",)
    assert "n_states=2" in repr(mdp)


def test_default_terminal_is_none_and_names_default():
    mdp = TabularMDP(P=np.ones((2, 1, 2)) / 2, R=np.zeros((2, 1)))
    assert not mdp.terminal.any()
    assert mdp.state_names == ("s0", "s1") and mdp.action_names == ("a0",)


def test_mdp_copies_its_inputs():
    P = np.ones((2, 1, 2)) / 2
    mdp = TabularMDP(P=P, R=np.zeros((2, 1)))
    P[0, 0, 0] = 7.0
    assert mdp.P[0, 0, 0] == 0.5


@pytest.mark.parametrize("P, given", [
    (np.ones((2, 2)) / 2, "(2, 2)"),
    (np.ones((2, 1, 3)) / 3, "(2, 1, 3)"),
    (np.ones((2, 1, 2, 1)) / 2, "(2, 1, 2, 1)"),
    (np.ones((0, 1, 0)), "(0, 1, 0)"),
])
def test_P_wrong_shape(P, given):
    with pytest.raises(ValueError) as err:
        TabularMDP(P=P, R=np.zeros((2, 1)))
    assert "P must have shape (S, A, S)" in str(err.value)
    assert given in str(err.value)


def test_P_ragged():
    with pytest.raises(ValueError, match=r"P must be an array of numbers with shape \(S, A, S\); got a list"):
        TabularMDP(P=[[[1.0, 0.0]], [[1.0]]], R=[[0.0], [0.0]])


def test_rows_must_sum_to_one():
    P = np.ones((2, 1, 2)) / 2
    P[1, 0] = [0.5, 0.4]
    with pytest.raises(ValueError) as err:
        TabularMDP(P=P, R=np.zeros((2, 1)))
    msg = str(err.value)
    assert "must sum to 1" in msg and "P[1, 0, :] sums to 0.9" in msg


def test_row_sum_tolerance_is_1e_8():
    P = np.ones((2, 1, 2)) / 2
    P[0, 0, 0] += 1e-10  # rounding noise: accepted
    TabularMDP(P=P, R=np.zeros((2, 1)))
    P[0, 0, 0] += 1e-7   # a real error: refused
    with pytest.raises(ValueError, match="within 1e-08"):
        TabularMDP(P=P, R=np.zeros((2, 1)))


def test_negative_P():
    P = np.array([[[1.1, -0.1]], [[0.0, 1.0]]])
    with pytest.raises(ValueError) as err:
        TabularMDP(P=P, R=np.zeros((2, 1)))
    assert "non-negative" in str(err.value) and "P[0, 0, 1] = -0.1" in str(err.value)


@pytest.mark.parametrize("R, given", [
    (np.zeros(2), "(2,)"), (np.zeros((2, 2)), "(2, 2)"), (np.zeros((1, 1)), "(1, 1)"),
])
def test_R_wrong_shape(R, given):
    with pytest.raises(ValueError) as err:
        TabularMDP(P=np.ones((2, 1, 2)) / 2, R=R)
    assert "R must have shape (S, A) = (2, 1)" in str(err.value) and given in str(err.value)


@pytest.mark.parametrize("which", ["P", "R"])
def test_non_finite_entries(which):
    P, R = np.ones((2, 1, 2)) / 2, np.zeros((2, 1))
    (P if which == "P" else R)[0, 0] = np.nan
    with pytest.raises(ValueError, match=f"{which} must contain only finite numbers"):
        TabularMDP(P=P, R=R)


@pytest.mark.parametrize("terminal", [[True], [0.0, 1.0], [0, 2], "ab"])
def test_terminal_mask_validated(terminal):
    with pytest.raises(ValueError, match="terminal must be a boolean mask"):
        TabularMDP(P=np.ones((2, 1, 2)) / 2, R=np.zeros((2, 1)), terminal=terminal)


def test_names_length_validated():
    with pytest.raises(ValueError, match="state_names must have 2 entries; got 3"):
        two_state(state_names=["a", "b", "c"])


# --------------------------------------------------------------------------- check_policy

def test_check_policy_accepts_distributions():
    mdp = hallway(n_tiles=3)
    policy = check_policy(mdp, [[0.2, 0.3, 0.5]] * 3)
    assert policy.dtype == float and policy.shape == (3, 3)


@pytest.mark.parametrize("policy, fragments", [
    (np.full((2, 3), 1 / 3), ["policy must have shape (S, A) = (3, 3)", "got shape (2, 3)"]),
    ([[1, 0, 0], [0.5, 0.6, 0], [0, 0, 1]], ["distribution over actions in every state", "state 1 sums to 1.1"]),
    ([[1, 0, 0], [1, 0, 0], [1.5, -0.5, 0]], ["distribution over actions in every state", "state 2"]),
    ([[1, 0, 0], [np.nan, 0, 1], [1, 0, 0]], ["distribution over actions in every state", "state 1"]),
    ([[1, 0, 0], [1, 0], [1, 0, 0]], ["policy must be an array of numbers", "got a list"]),
])
def test_check_policy_rejects(policy, fragments):
    with pytest.raises(ValueError) as err:
        check_policy(hallway(n_tiles=3), policy)
    for fragment in fragments:
        assert fragment in str(err.value)


# --------------------------------------------------------------------------- from_gymnasium

TABLE = {
    # state 0: action 0 is a fair coin between the goal (reward 1, terminated) and staying;
    # action 1 goes to state 1 for a cost; two outcomes share next state 1 and must add up
    0: {0: [(0.5, 2, 1.0, True), (0.5, 0, 0.0, False)],
        1: [(0.25, 1, -1.0, False), (0.75, 1, -1.0, False)]},
    1: {0: [(1.0, 2, 2.0, True)], 1: [(0.6, 0, 0.0, False), (0.4, 1, 0.5, False)]},
    2: {0: [(1.0, 2, 0.0, True)], 1: [(1.0, 2, 0.0, True)]},
}


def expected_table_arrays():
    P = np.zeros((3, 2, 3))
    P[0, 0] = [0.5, 0, 0.5]
    P[0, 1] = [0, 1, 0]
    P[1, 0] = [0, 0, 1]
    P[1, 1] = [0.6, 0.4, 0]
    P[2, :, 2] = 1
    R = np.array([[0.5, -1.0], [2.0, 0.2], [0.0, 0.0]])
    return P, R


def test_from_gymnasium_hand_written_table():
    mdp = TabularMDP.from_gymnasium(TABLE)
    P, R = expected_table_arrays()
    np.testing.assert_allclose(mdp.P, P)
    np.testing.assert_allclose(mdp.R, R)
    np.testing.assert_array_equal(mdp.terminal, [False, False, True])


def test_from_gymnasium_list_format_and_names():
    table = [[TABLE[s][a] for a in range(2)] for s in range(3)]
    mdp = TabularMDP.from_gymnasium(table, state_names="xyz", action_names=["flip", "walk"])
    np.testing.assert_allclose(mdp.P, expected_table_arrays()[0])
    assert mdp.state_names == ("x", "y", "z") and mdp.action_names == ("flip", "walk")


def test_from_gymnasium_values_by_hand():
    # The uniform policy at gamma = 0.5, written out by hand (V2 = 0, terminal):
    #   V0 = 0.5*(0.5 + 0.5*0.5*V0) + 0.5*(-1 + 0.5*V1)    -> 0.875 V0 - 0.25 V1 = -0.25
    #   V1 = 0.5*2 + 0.5*(0.2 + 0.5*(0.6 V0 + 0.4 V1))      -> -0.15 V0 + 0.9 V1 = 1.1
    mdp = TabularMDP.from_gymnasium(TABLE)
    A = np.array([[1 - 0.125, -0.25], [-0.15, 1 - 0.1]])
    b = np.array([0.25 - 0.5, 1.0 + 0.1])
    expected = np.linalg.solve(A, b)
    V = l5.evaluate_exact(mdp, np.full((3, 2), 0.5), 0.5)
    np.testing.assert_allclose(V[:2], expected)
    assert V[2] == 0.0


class FakeEnv:
    """Just enough of a Gymnasium environment: a wrapper whose .unwrapped has P and spaces."""

    class _Space:
        def __init__(self, n):
            self.n = n

    def __init__(self, table, n_states, n_actions):
        inner = type("Inner", (), {})()
        inner.P = table
        inner.observation_space = self._Space(n_states)
        inner.action_space = self._Space(n_actions)
        self.unwrapped = inner


def test_from_gymnasium_environment_object_uses_its_spaces():
    table = {0: {0: [(1.0, 1, 1.0, True)]}, 1: {0: [(1.0, 1, 0.0, True)]}}
    mdp = TabularMDP.from_gymnasium(FakeEnv(table, 2, 1))
    assert mdp.n_states == 2 and mdp.R[0, 0] == 1.0
    # with spaces larger than the table, the missing rows are reported, not silently zero
    with pytest.raises(ValueError, match="must sum to 1"):
        TabularMDP.from_gymnasium(FakeEnv(table, 2, 2))


@pytest.mark.parametrize("table, fragments", [
    ({0: {0: [(1.0, 0, 0.0)]}}, ["(prob, next_state, reward, terminated)", "P[0][0]"]),
    ({0: {0: [(1.0, 3, 0.0, False)]}}, ["next_state must be a state index in 0..0", "got 3"]),
    ({0: {0: [(1.0, 0.5, 0.0, False)]}}, ["next_state must be a state index", "got 0.5"]),
    ({0: {0: [(0.7, 0, 0.0, False)]}}, ["must sum to 1", "sums to 0.7"]),
    ({0: {0: [(1.0, 1, 0.0, True)], 1: [(1.0, 1, 0.0, True)]}, 1: {0: [(1.0, 1, 0.0, True)]}},
     ["must sum to 1", "P[1, 1, :] sums to 0"]),
    ({}, ["non-empty table"]),
])
def test_from_gymnasium_bad_tables(table, fragments):
    with pytest.raises(ValueError) as err:
        TabularMDP.from_gymnasium(table)
    for fragment in fragments:
        assert fragment in str(err.value)


def test_from_gymnasium_rejects_objects_without_a_table():
    with pytest.raises(ValueError, match="environment with a .P table; got object"):
        TabularMDP.from_gymnasium(object())


def test_lean_toward_dock_is_a_policy_and_its_ends_are_the_simple_policies():
    mdp = l5.hallway(6)
    policy = l5.mdp.lean_toward_dock(mdp, 0.7)
    np.testing.assert_allclose(l5.check_policy(mdp, policy).sum(axis=1), 1.0)
    np.testing.assert_array_equal(l5.mdp.lean_toward_dock(mdp, 1.0)[:5], l5.toward_dock(mdp)[:5])
    assert l5.mdp.lean_toward_dock(mdp, 0.0)[:5, l5.LEFT].tolist() == [1.0] * 5
    assert l5.mdp.lean_toward_dock(mdp, 0.7)[5].tolist() == [0.0, 1.0, 0.0]   # the dock: stay
    with pytest.raises(ValueError):
        l5.mdp.lean_toward_dock(mdp, 1.2)

"""Self-checks of chapter 9 (a DAgger preview: one round, a few rounds, and what DAgger asks for).

Each check passes, or raises :class:`~lecture5.checks.CheckFailed` with a hint that
names the likely mistake. No message contains an expected value: the checks compare
with the library's own round (:func:`lecture5.dagger.dagger_round`) and DAgger
(:func:`lecture5.dagger.dagger`) internally and report only what kind of difference they see.
"""

from __future__ import annotations

import numpy as np

from ..cloning import fit_bc, lane_features
from ..cliffwalk import kick_schedule, make_world, rollout_offsets
from ..dagger import DAGGER_EPISODES, dagger, dagger_round, shoulder_gaps
from ..lane import CLIFF_OFFSET, HORIZON, LanePolicy, expert_action, lane_rule
from . import Library, as_array, call_student, check_choice, check_personal, fail, passed, require

__all__ = ["check_dagger_round", "check_lab", "show_rounds", "check_question", "check_my_pairs", "check_my_gain",
           "ROUND_HELPERS", "LAB"]

#: Library functions a DAgger round may use (rolling out, the expert, the fit) and the helpers they call.
#: Calling the library's own round (``dagger_round``, ``dagger``) is what the exercise rules out.
ROUND_HELPERS = ("rollout_offsets", "rollout_many", "_check_policy", "_closed_loop", "_stacked_steering",
                 "lane_advance", "_road_yaw", "road_yaw", "linear", "expert", "from_rule", "__post_init__",
                 "__call__", "steer", "expert_action", "lane_rule", "lane_states",
                 "lane_features", "fit_bc", "predict", "<lambda>", "<genexpr>", "<listcomp>")

#: Exercise 9.2's set-up: ε, rounds, episodes per round and the seed of the one generator.
LAB = {"epsilon": 0.05, "n_rounds": 4, "n_episodes": DAGGER_EPISODES, "seed": 10}

_LABEL = "Exercise 9.1"
_RTOL = 1e-6


def _world():
    return make_world(0)


def _cases():
    """(name, args) of the visible cases; args = (w, states, actions, kicks, expert)."""
    world = _world()
    kicks = kick_schedule(0.05, HORIZON, 20, rng=np.random.default_rng(1))
    off_the_road = np.full((2, 40), 1.5)            # kicked left at every step: the clone leaves the road
    off_the_road[1] *= -1.0
    few = world.demos.states[:5], world.demos.actions[:5]
    return [
        ("dagger_round(world.w_clone, demos, kicks of 20 episodes, l5.expert_action)",
         (world.w_clone, world.demos.states, world.demos.actions, kicks, expert_action)),
        ("dagger_round(world.w_recovery, 5 demos, kicks that push the car off the road, l5.expert_action)",
         (world.w_recovery, *few, off_the_road, expert_action)),
        ("dagger_round(world.w_clone, 5 demos, kicks of 20 episodes, l5.lane.lane_rule)",
         (world.w_clone, *few, kicks, lane_rule)),
    ]


def _rows(states, actions):
    """(state, action) triples sorted row by row, so the order of the new pairs does not matter."""
    T = np.column_stack([states, actions])
    return T[np.lexsort(T.T[::-1])]


def _same_data(S, A, S_want, A_want) -> bool:
    return S.shape == S_want.shape and A.shape == A_want.shape and np.allclose(
        _rows(S, A), _rows(S_want, A_want), rtol=_RTOL, atol=1e-9)


def _visited(policy, kicks, upto_last=False, on_road_only=True):
    y, th = rollout_offsets(policy, kicks)
    if not upto_last:
        y, th = y[:, :-1], th[:, :-1]
    keep = np.abs(y) <= CLIFF_OFFSET if on_road_only else np.ones(y.shape, bool)
    return np.column_stack([y[keep], th[keep]])


def _unpack(out, what):
    if out is None:
        fail(_LABEL, f"{what} returned None: did you forget the `return` statement?")
    if not isinstance(out, (tuple, list)) or len(out) != 3:
        fail(_LABEL, f"{what} must return three things, (w_new, states_new, actions_new); "
                     f"got {type(out).__name__}.")
    w = as_array(_LABEL, out[0], f"{what}[0] (w_new)")
    S = as_array(_LABEL, out[1], f"{what}[1] (states_new)")
    A = as_array(_LABEL, out[2], f"{what}[2] (actions_new)")
    if w.shape != (3,):
        fail(_LABEL, f"on {what}: w_new must hold 3 weights on (offset, heading, 1); got shape {w.shape}.")
    if S.ndim != 2 or S.shape[1] != 2:
        fail(_LABEL, f"on {what}: states_new must have one row (offset, heading) per state; got shape {S.shape}.")
    if A.shape != (S.shape[0],):
        fail(_LABEL, f"on {what}: actions_new needs one action per state, shape ({S.shape[0]},); "
                     f"got shape {A.shape}.")
    return w, S, A


def _diagnose(args, w_new, S, A):
    """A hint for a wrong round, or None if it is right."""
    w, S0, A0, kicks, expert = args
    w_want, S_want, A_want = dagger_round(w, S0, A0, kicks, expert)
    n0, m = len(A0), len(A_want) - len(A0)
    if len(A) == m and len(A0):
        return ("your data set holds only this round's pairs: DAgger aggregates, it keeps every earlier pair "
                "(the demonstrations too) and adds the new ones.")
    if len(A) == n0:
        return "no new pairs were added: label the states your rollout visited and append them to the data set."
    old_first = len(A) >= n0 and np.allclose(S[:n0], S0) and np.allclose(A[:n0], A0)
    if len(A) != len(A_want):
        extra = len(A) - n0
        if extra == _visited(LanePolicy.linear(w), kicks, upto_last=True).shape[0]:
            return ("you also labelled the last state s_H: the clone steers from s_0 .. s_(H-1); s_H is where "
                    "the episode ends (offsets[:, :-1]).")
        by_expert = _visited(LanePolicy.expert(), kicks)
        if old_first and extra == len(by_expert) and np.allclose(_rows(S[n0:], 0 * A[n0:]),
                                                                 _rows(by_expert, np.zeros(len(by_expert)))):
            return ("those are the states the expert visits: DAgger rolls out the *current clone* w, so that the "
                    "expert labels the states the clone itself gets into.")
        if extra == _visited(LanePolicy.linear(w), kicks, on_road_only=False).shape[0]:
            return ("you labelled the states after the car left the road too: once |offset| > CLIFF_OFFSET the "
                    "car is frozen in the ditch and steers no more; keep only the states still on the road.")
        return ("the number of new pairs is not the number of on-road states s_0 .. s_(H-1) of your rollouts: "
                "roll out w under the given kicks, keep the states with |offset| <= CLIFF_OFFSET before the last "
                "step, one row per state.")
    if not old_first:
        return "keep the old data first, unchanged, and append the new pairs after them."
    S_new, A_new = S[n0:], A[n0:]
    if _same_data(S_new, A_new, S_want[n0:], A_want[n0:]):
        pass
    elif np.allclose(A_new, lane_features(S_new) @ np.asarray(w, float), rtol=_RTOL, atol=1e-9):
        return ("the new labels are the clone's own actions: DAgger asks the *expert* what to do in each visited "
                "state (call expert(states)); relabelling with the clone teaches it nothing.")
    elif not np.allclose(A_new, np.asarray(expert(S_new), float).reshape(-1), rtol=_RTOL, atol=1e-9):
        return ("label the new states with the `expert` you are given (it is not always l5.expert_action): "
                "expert(states) returns one action per state.")
    else:
        return ("the new states are not the ones your clone visits under these kicks: roll out w itself "
                "(l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)), one row per state s_t with t < H "
                "still on the road.")
    if np.allclose(w_new, np.asarray(w, float), rtol=_RTOL, atol=1e-9) and not np.allclose(w_want, w):
        return "w_new is the old w: refit by least squares on the whole aggregated data set."
    if np.allclose(w_new, fit_bc(lane_features(S_new), A_new), rtol=_RTOL, atol=1e-8):
        return ("w_new is fit on this round's new pairs only: refit on the whole aggregated data set "
                "(old pairs and new ones).")
    if not np.allclose(w_new, w_want, rtol=_RTOL, atol=1e-8):
        return ("w_new is not the least-squares fit of the features φ(s) = (offset, heading, 1) of states_new "
                "to actions_new (l5.fit_bc(l5.lane_features(states_new), actions_new), or np.linalg.lstsq).")
    return None


def check_dagger_round(dagger_round_fn) -> None:
    """Exercise 9.1: ``dagger_round(w, states, actions, kicks, expert) -> (w_new, states_new, actions_new)``."""
    require(dagger_round_fn, _LABEL)
    if not callable(dagger_round_fn):
        fail(_LABEL, f"dagger_round must be a function, got {type(dagger_round_fn).__name__}.")
    for i, (what, args) in enumerate(_cases()):
        given = tuple(a.copy() if isinstance(a, np.ndarray) else a for a in args)
        spy = {"modules": ("lecture5",), "allowed": ROUND_HELPERS,
               "advice": "write the round yourself (rolling out, the expert and l5.fit_bc are allowed)."} \
            if i == 0 else {}
        out = call_student(_LABEL, dagger_round_fn, *given, what=what, **spy)
        w_new, S, A = _unpack(out, what)
        if any(isinstance(a, np.ndarray) and not np.array_equal(a, b) for a, b in zip(args, given)):
            fail(_LABEL, f"on {what}: your function changed its inputs (states, actions or kicks); build new "
                         "arrays (np.concatenate) instead of writing into the old ones.")
        hint = _diagnose(args, w_new, S, A)
        if hint:
            fail(_LABEL, f"on {what}: {hint}")
    passed(_LABEL, "your round rolls out the clone, asks the expert about every state it steered from, keeps "
                   "the old data and refits on all of it.")


# ---------------------------------------------------------------------------
# Exercise 9.2: a few rounds, from one generator.

def _lab_reference(rounds_from_bc=False, fresh_rng=False, from_demos=False):
    """The weights and sizes of LAB's rounds, done right or with one known mistake."""
    world = _world()
    eps, n_rounds, n, seed = LAB["epsilon"], LAB["n_rounds"], LAB["n_episodes"], LAB["seed"]
    if not (rounds_from_bc or fresh_rng or from_demos):
        run = dagger(eps, n_rounds, n, rng=np.random.default_rng(seed), demos=world.demos)
        return [np.asarray(w) for w in run.weights], list(run.n_samples)
    rng = np.random.default_rng(seed)
    w, S, A = world.w_clone, world.demos.states, world.demos.actions
    weights, sizes = [w], [len(A)]
    for _ in range(n_rounds):
        if fresh_rng:
            rng = np.random.default_rng(seed)
        if from_demos:
            S, A = world.demos.states, world.demos.actions
        kicks = kick_schedule(eps, HORIZON, n, rng=rng)
        w, S, A = dagger_round(weights[0] if rounds_from_bc else w, S, A, kicks)
        weights.append(w)
        sizes.append(len(A))
    return weights, sizes


def _weights_match(got, want) -> bool:
    return len(got) == len(want) and all(np.allclose(g, x, rtol=_RTOL, atol=1e-8) for g, x in zip(got, want))


def check_lab(lab_weights, lab_sizes) -> None:
    """Exercise 9.2: the clone and the data set size after rounds 0..LAB['n_rounds'], from one generator."""
    label = "Exercise 9.2"
    require(lab_weights, label)
    require(lab_sizes, label)
    n_rounds = LAB["n_rounds"]
    try:
        weights = [np.asarray(w, dtype=float).reshape(-1) for w in lab_weights]
        sizes = [float(n) for n in lab_sizes]
    except (TypeError, ValueError):
        fail(label, "lab_weights must be a list of weight arrays and lab_sizes a list of numbers.")
    if len(weights) != len(sizes):
        fail(label, "lab_weights and lab_sizes need one entry per round, the same number of each.")
    if len(weights) == n_rounds:
        fail(label, f"start both lists with round 0, behaviour cloning's own fit on the demonstrations, "
                    f"then one entry after each of the {n_rounds} rounds.")
    if len(weights) != n_rounds + 1:
        fail(label, f"one entry for round 0 (BC) and one after each of the {n_rounds} rounds.")
    if any(w.shape != (3,) or not np.isfinite(w).all() for w in weights):
        fail(label, "every entry of lab_weights must hold 3 finite weights on (offset, heading, 1).")
    if not np.allclose(weights[0], _world().w_clone, rtol=_RTOL, atol=1e-8):
        fail(label, "round 0 must be the clean clone itself, world.w_clone (fit on world.demos).")
    want_w, want_n = _lab_reference()
    if _weights_match(weights, want_w) and sizes == [float(n) for n in want_n]:
        passed(label, "every round's clone and data set size agree with the library's DAgger run from the same seed.")
        return
    for kwargs, hint in (
            ({"rounds_from_bc": True}, "every round rolls out the BC clone: roll out the *newest* clone, the w "
                                       "that the previous round returned, so the expert labels the states that "
                                       "clone gets into."),
            ({"fresh_rng": True}, "every round saw the same kicks: make the generator once, before the loop, and "
                                  "draw each round's kicks from it."),
            ({"from_demos": True}, "every round started again from the demonstrations: pass the aggregated "
                                   "states and actions that the previous round returned to the next one.")):
        bad_w, bad_n = _lab_reference(**kwargs)
        if _weights_match(weights, bad_w) or sizes == [float(n) for n in bad_n]:
            fail(label, hint)
    if any(b <= a for a, b in zip(sizes, sizes[1:])):
        fail(label, "the data set must grow every round: each round adds the states the clone visited.")
    fail(label, f"your rounds differ from DAgger's: one generator rng = np.random.default_rng(seed) before the "
                f"loop; each round kicks = l5.cliffwalk.kick_schedule(epsilon, l5.lane.HORIZON, n_episodes, rng=rng), "
                f"then your dagger_round with l5.expert_action on the newest clone and the aggregated data.")


def show_rounds(lab_weights, lab_sizes) -> None:
    """Print Exercise 9.2's rounds as a table (data set size, weights, shoulder gap), or a reminder.

    Never raises: before the exercise is answered it says so instead.
    """
    try:
        weights = [np.asarray(w, dtype=float).reshape(3) for w in lab_weights]
        sizes = [int(n) for n in lab_sizes]
        if len(weights) != len(sizes) or not weights:
            raise ValueError
    except (TypeError, ValueError):
        print("  your rounds appear here once Exercise 9.2 has lab_weights and lab_sizes.")
        return
    print(f"{'round':>5} | {'pairs':>6} | {'w (offset, heading, 1)':>24} | clone - expert at 1 m (rad/s)")
    for i, (w, n, g) in enumerate(zip(weights, sizes, shoulder_gaps(weights))):
        print(f"{i:>5} | {n:>6} | {' '.join(f'{v:7.3f}' for v in w):>24} | {g:+.2f}")


# ---------------------------------------------------------------------------
# Chapter question.

_QUESTION = "1f0fadc1fd30d19c"  # answer_hash of the right letter, salted with its label
_QUESTION_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "Training on the learner's own states is what turns BC's T² into uTε_N, but ε_N is only half of the "
         "bound: u, the cost one wrong action can add to the rest of the episode, multiplies it. When a single "
         "slip topples the stack, u is as large as the remaining horizon.",
    "b": "Right. u bounds how much one wrong action, followed by the expert's play, can raise the cost of the "
         "rest of the episode. A toppled stack that cannot be rebuilt costs every remaining step, so u is of "
         "order T, and uTε_N is of order T²ε_N: behavior cloning's growth again, however good the data. DAgger's "
         "linear cost needs mistakes that can be undone (Ross, Gordon & Bagnell 2011).",
    "c": "The expert can always be asked: in a state where the stack has fallen every action is equally bad, "
         "and any of them is a valid label. The bound does still hold for this task, it just promises little, "
         "because of the factor u in front of Tε_N.",
    "d": "The guarantee is for the best of the rounds' clones, or a mixture of them, not for the last one, and "
         "ε_N is the best the class can do on the states of all rounds. Neither changes the factor u, which "
         "here grows with T.",
}


def check_question(answer) -> None:
    """Chapter 9 question: what DAgger's bound J <= J* + uTε_N + O(1) promises when mistakes cannot be undone."""
    check_choice(answer, label="Chapter 9 question", answer=_QUESTION, feedback=_QUESTION_FEEDBACK)


# ---------------------------------------------------------------------------
# Exercise 9.3: now yours -- one round of the clean clone over the student's own kicked episode.

def _my_kicks(n):
    return np.asarray([n.kicks], dtype=float)


def _my_visited(n, upto_last=False, on_road_only=True):
    """The states a round over the student's episode labels (or a slip's version of them)."""
    return _visited(LanePolicy.linear(_world().w_clone), _my_kicks(n), upto_last, on_road_only)


def _my_pairs(n):
    """How many labelled pairs the round adds: s_0..s_(H-1) while on the road."""
    return len(_my_visited(n))


def _refit(n, visited=None, new_only=False):
    """The clone's weights refit after the round (or after a slip's version of it)."""
    world = _world()
    visited = _my_visited(n) if visited is None else visited
    if new_only:
        S, A = visited, expert_action(visited)
    else:
        S = np.concatenate([world.demos.states, visited])
        A = np.concatenate([world.demos.actions, expert_action(visited)])
    return fit_bc(lane_features(S), A)


def _refit_gain(n, visited=None, new_only=False):
    return float(_refit(n, visited, new_only)[0])


def _my_gain(n):
    """The new clone's offset gain w_new[0] after the round, on the demonstrations plus the new pairs."""
    return _refit_gain(n)


_PAIRS_MISTAKES = [
    ("That counts all H + 1 states, s_H and the ones in the ditch included. The clone steers from s_0 to "
     "s_(H-1) only, and only while it is on the road.", lambda n: n.horizon + 1),
    ("That counts s_0 to s_(H-1) of the whole episode. Your car leaves the road before the end: past "
     "l5.lane.CLIFF_OFFSET it is frozen in the ditch and steers no more, so those states get no label.",
     lambda n: n.horizon),
    ("One too many: the first state past the lane's edge (|offset| > CLIFF_OFFSET) is already off the road.",
     lambda n: _my_pairs(n) + 1),
    ("One too few: s_0, where the episode starts, is a state the clone steers from, and it is labelled too.",
     lambda n: _my_pairs(n) - 1),
]
_GAIN_MISTAKES = [
    ("That is the clean clone's own offset gain: the round refits the clone on the aggregated data.",
     lambda n: float(_world().w_clone[0])),
    ("That is a fit on the new pairs only. DAgger aggregates: the refit uses the demonstrations and the new "
     "pairs together.", lambda n: _refit_gain(n, new_only=True)),
    ("That fit also labels states in the ditch. Keep only the states the clone steered from while on the "
     "road.", lambda n: _refit_gain(n, _my_visited(n, on_road_only=False))),
    ("That fit also labels s_H, where the episode ends and nobody steers.",
     lambda n: _refit_gain(n, _my_visited(n, upto_last=True, on_road_only=False))),
    ("That looks like the heading gain w_new[1]; the offset gain is the first weight, w_new[0].",
     lambda n: float(_refit(n)[1])),
]


def check_my_pairs(pairs_mine) -> None:
    """Now yours: how many labelled pairs one round adds from the student's own kicked episode."""
    check_personal(pairs_mine, label="Exercise 9.3a", item="round", answer=_my_pairs, mistakes=_PAIRS_MISTAKES,
                   decimals=0,
                   otherwise="Count the states s_0, ..., s_(H-1) of your episode at which the car is still on the "
                             "road (l5.shift.steered_from marks them); a whole number.",
                   explanation="Every one of them is a state the clean demonstrations never showed.")


def check_my_gain(gain_mine) -> None:
    """Now yours: the offset gain w_new[0] of the clone refit after the student's own round (3 decimals)."""
    check_personal(gain_mine, label="Exercise 9.3b", item="round", answer=_my_gain, mistakes=_GAIN_MISTAKES,
                   otherwise="Run your dagger_round once from world.w_clone and the demonstrations with your kicks "
                             "and l5.expert_action, and report w_new[0]; 3 decimals.",
                   explanation="A handful of labelled shoulder states moves the weights of a fit on 1,200 "
                               "demonstrations: they are where the demonstrations had nothing to say.")

"""Self-checks of chapter 5 (the Bellman idea): the two hand backups, the backup and policy
evaluation code lab, and the chapter question.

A failing check names the likely mistake; no message contains an expected value.
"""

from __future__ import annotations

import contextlib
import math

import numpy as np

from ..evaluation import bellman_backup as _lib_backup
from ..evaluation import evaluate_exact, evaluation_sweeps
from ..mdp import RIGHT, TabularMDP, hallway, toward_dock
from ..value_sims import lean_toward_dock
from . import CheckFailed, check_choice, check_number, fail, passed, require
from . import call_student
from ..grading.hidden import library_calls

__all__ = ["check_hand_VB", "check_hand_VA", "check_backup", "check_policy_evaluation", "check_quiz",
           "FORBIDDEN_MODULES", "practice_mdp", "reference_backup_for"]

#: Library modules the code lab must not call.
FORBIDDEN_MODULES = ("lecture5.evaluation", "lecture5.value_sims")

_VB = "fbb21f93cfa13c3f"
_VB_HINTS = {
    "d34132ddef03765a": "The +1.0 is the reward of the move from B into the dock: it is collected now, "
                        "so it is not discounted. Only the *next state's value* gets the factor γ.",
    "4774edbc0a86b095": "The dock's value is 0, but V(B) also counts the reward of the step that gets there.",
    "a2c170b2e0c0496a": "The move that arrives at the dock pays +1.0 instead of the step cost.",
    "5db98d413d233d09": "The dock is terminal: its value is 0, not +1.0. The +1.0 is the reward of the move.",
}
_VA = "edf0a09c17d1b136"
_VA_HINTS = {
    "d34132ddef03765a": "You forgot γ: the value of the next state B is discounted by γ = 0.9.",
    "58e619c24db567db": "You discounted the step cost as well. The reward of this step is collected now; "
                        "only V(B) gets the factor γ.",
    "e6a0c3522c49e081": "You multiplied by γ twice: V(A) = r + γ·V(B), with V(B) as you found it.",
    "a2c170b2e0c0496a": "That is one backup from the initial guess V(B) = 0. Use V(B) from the first part.",
    "eacc36efe77e4918": "The move from B into the dock pays +1.0; V(B) already includes it, so use V(B).",
    "fbb21f93cfa13c3f": "That is V(B). A pays its own step cost before it gets to B.",
}

_QUIZ = "fdeae43939c049bb"
_QUIZ_HINTS = {
    "a": "The step cost is paid on the move from A to B, so a higher cost must lower V(A).",
    "b": "V(A) = r + γ·V(B): the reward of this step is not discounted, only V(B) is.",
    "c": "The move from B into the dock pays +1.0 instead of a cost, so V(B) is unchanged; "
         "A pays the step cost only once.",
}
_QUIZ_EXPLANATION = ("V(B) does not change, because B's move into the dock pays +1.0 and no cost. "
                     "Then one backup gives V(A) = −0.2 + 0.9 · V(B).")


def check_hand_VB(V_B) -> None:
    """V(B) of the A → B → DOCK chain under "always right", γ = 0.9."""
    check_number(V_B, label="Exercise 5.1a", answer=_VB, hints=_VB_HINTS,
                 otherwise="Use V(B) = r(B, right) + γ·V(DOCK), with the dock's value equal to 0.",
                 explanation="Nothing comes after the dock, so V(B) is just the reward of the last move.")


def check_hand_VA(V_A) -> None:
    """V(A) of the A → B → DOCK chain, by one backup from V(B)."""
    check_number(V_A, label="Exercise 5.1b", answer=_VA, hints=_VA_HINTS,
                 otherwise="Use V(A) = r(A, right) + γ·V(B), with the V(B) you found above.",
                 explanation="The information travelled backwards: first V(B) from the dock, then V(A) from V(B).")


def check_quiz(answer) -> None:
    """Chapter 5 question: V(A) with a step cost of −0.2."""
    check_choice(answer, label="Chapter 5 question", answer=_QUIZ, hints=_QUIZ_HINTS,
                 explanation=_QUIZ_EXPLANATION)


def practice_mdp() -> TabularMDP:
    """A small random-looking MDP with 2 actions, stochastic moves and a terminal state with a reward
    row of its own (so that holding terminal values at 0 matters)."""
    P = np.array([
        [[0.7, 0.3, 0.0, 0.0], [0.1, 0.0, 0.5, 0.4]],
        [[0.0, 0.2, 0.8, 0.0], [0.5, 0.0, 0.0, 0.5]],
        [[0.3, 0.0, 0.3, 0.4], [0.0, 0.6, 0.2, 0.2]],
        [[0.0, 0.0, 0.0, 1.0], [0.5, 0.0, 0.0, 0.5]],
    ])
    R = np.array([[0.5, -1.0], [2.0, 0.0], [-0.5, 1.5], [3.0, 3.0]])
    return TabularMDP(P, R, terminal=[False, False, False, True],
                      state_names=("s0", "s1", "s2", "end"), action_names=("a0", "a1"))


# ---------------------------------------------------------------------------
# Exercise 5.2: bellman_backup(mdp, policy, V, gamma)

def _sweep_in_place(mdp, policy, V, gamma, order):
    V = np.array(V, dtype=float)
    for s in order:
        if mdp.terminal[s]:
            V[s] = 0.0
            continue
        V[s] = sum(policy[s, a] * (mdp.R[s, a] + gamma * mdp.P[s, a] @ V) for a in range(mdp.n_actions))
    return V


def _backup_mistakes(mdp, policy, V, gamma):
    """(wrong value, hint) pairs for the typical mistakes in one sweep."""
    V = np.asarray(V, dtype=float)
    P_pi = np.einsum("sa,sat->st", policy, mdp.P)
    r_pi = np.einsum("sa,sa->s", policy, mdp.R)
    live = ~mdp.terminal
    n = mdp.n_states
    out = [(V.copy(), "Your function returns V unchanged: compute and return the new values.")]
    out.append((_sweep_in_place(mdp, policy, V, gamma, range(n)),
                "You updated V in place, so later states already saw new values of earlier ones. One "
                "synchronous sweep computes every new value from the *old* V: build a new array."))
    out.append((_sweep_in_place(mdp, policy, V, gamma, range(n - 1, -1, -1)),
                "You updated V in place (from the last state down). One synchronous sweep computes every "
                "new value from the *old* V: build a new array."))
    out.append((r_pi + gamma * P_pi @ V,
                "Terminal states must stay at 0: set V_new[mdp.terminal] = 0 after the sweep."))
    held = r_pi + P_pi @ V
    held[~live] = 0.0
    out.append((held, "γ is missing: the next state's value is discounted, V ← r_π + γ P_π V."))
    for a in range(mdp.n_actions):
        wrong = mdp.R[:, a] + gamma * P_pi @ V
        wrong[~live] = 0.0
        out.append((wrong, "Your rewards are those of one fixed action. Weight r(s, a) by π(a|s) and sum "
                           "over the actions: r_π(s) = Σ_a π(a|s) r(s, a)."))
        wrong = r_pi + gamma * mdp.P[:, a] @ V
        wrong[~live] = 0.0
        out.append((wrong, "Your next-state values follow one fixed action. Weight p(s'|s, a) by π(a|s): "
                           "P_π(s, s') = Σ_a π(a|s) p(s'|s, a)."))
    for agg, what in ((mdp.R.mean(axis=1), "averaged"), (mdp.R.sum(axis=1), "summed"),
                      (mdp.R.max(axis=1), "maximised")):
        wrong = agg + gamma * P_pi @ V
        wrong[~live] = 0.0
        out.append((wrong, f"You {what} r(s, a) over the actions without the policy's weights; use "
                           "r_π(s) = Σ_a π(a|s) r(s, a)."))
    wrong = gamma * (r_pi + P_pi @ V)
    wrong[~live] = 0.0
    out.append((wrong, "You discounted the reward of this step too; only the next state's value gets γ."))
    return out


def _backup_cases():
    m6 = hallway(6)
    m3 = hallway(3)
    pm = practice_mdp()
    pm_policy = np.array([[0.3, 0.7], [0.6, 0.4], [0.5, 0.5], [1.0, 0.0]])
    return [
        ("the 6-tile hallway, 'always right', V = 0", m6, toward_dock(m6), np.zeros(6), 0.9),
        ("the 3-tile chain, 'always right', V = (2, -1, 0)", m3, toward_dock(m3), np.array([2.0, -1.0, 0.0]), 0.8),
        ("the 6-tile hallway, right 70% / left 30%", m6, lean_toward_dock(m6, 0.7),
         np.array([0.4, -0.3, 0.2, 0.6, 0.1, 0.0]), 0.9),
        ("a 4-state MDP with random moves, V(end) = 1.5 given", pm, pm_policy,
         np.array([1.0, -2.0, 0.5, 1.5]), 0.7),
    ]


def _as_vector(label, out, n, context):
    if out is None:
        fail(label, f"{context} returned None: did you forget the `return` statement?")
    try:
        arr = np.asarray(out, dtype=float)
    except (TypeError, ValueError):
        fail(label, f"{context} returned {type(out).__name__}; return the new values as an array of shape (S,).")
    if arr.shape != (n,):
        fail(label, f"{context} returned shape {arr.shape}; return one value per state, shape ({n},).")
    if not np.all(np.isfinite(arr)):
        fail(label, f"{context} returned a value that is not finite.")
    return arr


def check_backup(bellman_backup) -> None:
    """Check one synchronous sweep ``bellman_backup(mdp, policy, V, gamma)`` and diagnose mistakes."""
    label = "Exercise 5.2"
    require(bellman_backup, label)
    for name, mdp, policy, V, gamma in _backup_cases():
        context = f"bellman_backup on {name}, γ = {gamma}"
        V_in = V.copy()
        out = _as_vector(label, call_student(label, bellman_backup, mdp, policy, V_in, gamma, what=context),
                         mdp.n_states, context)
        if not np.array_equal(V_in, V):
            fail(label, f"{context}: your function changed the V it was given. Build a new array; the "
                        "sweep reads only the old values.")
        want = _lib_backup(mdp, policy, V, gamma)
        if np.allclose(out, want, atol=1e-9, rtol=0):
            continue
        for wrong, hint in _backup_mistakes(mdp, policy, V, gamma):
            if np.allclose(out, wrong, atol=1e-9, rtol=0):
                fail(label, f"{context}: {hint}")
        bad = [mdp.state_names[s] for s in np.flatnonzero(np.abs(out - want) > 1e-9)]
        fail(label, f"{context}: the new values of {', '.join(bad)} do not match "
                    "V(s) = Σ_a π(a|s) [r(s, a) + γ Σ_s' p(s'|s, a) V(s')].")
    _, calls = library_calls(bellman_backup, *_backup_cases()[2][1:], modules=FORBIDDEN_MODULES)
    if calls:
        fail(label, f"your function calls {', '.join(calls)}; write the sweep yourself. The graded tests "
                    "give no points to a function that calls the library's backup.")
    passed(label, "one synchronous sweep, terminal states held at 0, on hallways and on a random MDP.")


# ---------------------------------------------------------------------------
# Exercise 5.3: policy_evaluation(mdp, policy, gamma, tol)

def _reference_backup(mdp, policy, V, gamma):
    """A correct synchronous sweep (numpy only), swapped in while Exercise 5.3 is checked."""
    policy = np.asarray(policy, dtype=float)
    V = np.asarray(V, dtype=float)
    out = np.einsum("sa,sa->s", policy, mdp.R) + gamma * np.einsum("sa,sat,t->s", policy, mdp.P, V)
    out[mdp.terminal] = 0.0
    return out


@contextlib.contextmanager
def reference_backup_for(func):
    """While active, the name ``bellman_backup`` seen by ``func`` is a correct backup.

    So Exercise 5.3 is checked on its sweeping logic alone, and a slip in 5.2
    is not counted twice.
    """
    namespace = getattr(func, "__globals__", None)
    if namespace is None or "bellman_backup" not in namespace:
        yield
        return
    saved = namespace["bellman_backup"]
    namespace["bellman_backup"] = _reference_backup
    try:
        yield
    finally:
        namespace["bellman_backup"] = saved


def check_policy_evaluation(policy_evaluation) -> None:
    """Check that ``policy_evaluation`` sweeps to the fixed point V^π (with a correct backup swapped in)."""
    label = "Exercise 5.3"
    require(policy_evaluation, label)
    with reference_backup_for(policy_evaluation):
        _check_policy_evaluation(label, policy_evaluation)


def _check_policy_evaluation(label, policy_evaluation) -> None:
    m10 = hallway(10)
    pm = practice_mdp()
    cases = [
        ("the 10-tile hallway, 'always right'", m10, toward_dock(m10), 0.9),
        ("the 10-tile hallway, right 80% / left 20%", m10, lean_toward_dock(m10, 0.8), 0.95),
        ("a 4-state MDP with random moves", pm, np.array([[0.3, 0.7], [0.6, 0.4], [0.5, 0.5], [1.0, 0.0]]), 0.7),
    ]
    for name, mdp, policy, gamma in cases:
        context = f"policy_evaluation on {name}, γ = {gamma}, tol = 1e-10"
        out = _as_vector(label, call_student(label, policy_evaluation, mdp, policy, gamma, 1e-10, what=context),
                         mdp.n_states, context)
        exact = evaluate_exact(mdp, policy, gamma)
        if np.allclose(out, exact, atol=1e-7, rtol=0):
            continue
        if np.allclose(out, 0.0):
            fail(label, f"{context}: you returned the starting guess. Sweep until the values stop moving.")
        history = evaluation_sweeps(mdp, policy, gamma, n_sweeps=60)
        for k in range(1, 61):
            if np.allclose(out, history[k], atol=1e-9, rtol=0):
                fail(label, f"{context}: your values are those after a fixed {k} sweep(s), short of the "
                            "fixed point. Repeat until the largest change of a sweep is below tol.")
        fail(label, f"{context}: your values are not the fixed point of the backup (this check runs your "
                    "function with a correct bellman_backup). Check that you start from V = 0, feed each "
                    "sweep's output into the next one, and stop only when max |V_new − V| < tol.")
    lean = lean_toward_dock(m10, 0.8)
    loose = _as_vector(label, call_student(label, policy_evaluation, m10, lean, 0.9, 0.05,
                                           what="policy_evaluation with tol = 0.05"), 10, "tol = 0.05")
    if np.allclose(loose, evaluate_exact(m10, lean, 0.9), atol=1e-9, rtol=0):
        fail(label, "with tol = 0.05 your function still sweeps all the way to the fixed point: stop as "
                    "soon as the largest change in one sweep is below tol.")
    _, calls = library_calls(policy_evaluation, *cases[1][1:], 1e-8, modules=FORBIDDEN_MODULES)
    if calls:
        fail(label, f"your function calls {', '.join(calls)}; sweep with your own bellman_backup. The "
                    "graded tests give no points to the library's evaluation.")
    passed(label, "your sweeps reach V^π on both hallways and on the random MDP.")

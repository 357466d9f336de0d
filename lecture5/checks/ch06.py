"""Self-checks of chapter 6 (behavior cloning by least squares).

Each check passes, or raises :class:`~lecture5.checks.CheckFailed` with a hint
naming the likely mistake. No message contains an expected value: the
references are computed here from the library and only compared, never shown.
"""

from __future__ import annotations

import math

import numpy as np

from . import check_choice, fail, passed, require
from . import call_student as _call_student
from ..grading.hidden import library_calls

__all__ = ["check_fit_clone", "check_clone_actions", "check_rmse_off_band", "check_quiz",
           "library_calls", "call_student", "demo_data", "DEMO_SEED"]

#: Seed of the demonstrations used in the chapter (and by the cliff walk of chapter 7).
DEMO_SEED = 0


def demo_data():
    """The chapter's demonstrations: ``lecture5.expert_demos(rng=default_rng(DEMO_SEED))``."""
    from ..bc import expert_demos

    return expert_demos(rng=np.random.default_rng(DEMO_SEED))


def call_student(label, func, *args, what="your function", allowed=()):
    """Call the student's function under the spy; turn crashes and library calls into hints."""
    if not callable(func):
        fail(label, f"expected a function, got {type(func).__name__}.")
    result, calls = library_calls(_call_student, label, func, *args, what=what, allowed=allowed)
    if calls:
        fail(label, f"{what} calls lecture5's own code ({', '.join(calls)}); write it with numpy only, "
                    "that is the exercise (the graded tests give no points for it).")
    return result


def _as_array(label, value, what):
    if value is None:
        fail(label, f"{what} returned None: did you forget the `return` statement?")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        fail(label, f"{what} returned {type(value).__name__}; return a numpy array of numbers.")
    if not np.all(np.isfinite(arr)):
        fail(label, f"{what} returned NaN or inf values.")
    return arr


def _close(a, b, tol=1e-6):
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= tol * (1.0 + np.abs(b))))


# ---------------------------------------------------------------------------
# Exercise 6.1: fit_clone(states, actions) -> w of shape (3,).

def _reference_fit(states, actions):
    from ..bc import fit_bc, lane_features

    return fit_bc(lane_features(states), actions)


def _fit_cases():
    rng = np.random.default_rng(61)
    S = np.column_stack([rng.uniform(-0.5, 0.5, 12), rng.uniform(-0.1, 0.1, 12)])
    exact = S @ np.array([0.7, -1.9]) + 0.25
    demos = demo_data()
    return [(S, exact), (demos.states, demos.actions)]


def check_fit_clone(fit_clone) -> None:
    """Exercise 6.1: ``fit_clone(states, actions)`` returns the least-squares weights on (offset, heading, 1)."""
    label = "Exercise 6.1"
    for states, actions in _fit_cases():
        w = _as_array(label, call_student(label, fit_clone, states.copy(), actions.copy(), what="fit_clone"),
                      "fit_clone")
        ref = _reference_fit(states, actions)
        if w.ndim != 1:
            fail(label, f"fit_clone returned an array of shape {w.shape}; return a flat vector of 3 weights "
                        "(np.linalg.lstsq returns a tuple: keep only its first element).")
        if w.shape == (2,):
            fail(label, "You returned 2 weights. The expert also holds a steady counter-steer against the "
                        "crosswind: add a constant column of ones (the bias) to your features.")
        if w.shape == (1,):
            fail(label, "You returned 1 weight: the expert steers on both the offset and the heading, and "
                        "holds a constant counter-steer; use all three features (offset, heading, 1).")
        if w.shape != (3,):
            fail(label, f"fit_clone returned {w.size} weights; expected one per feature (offset, heading, 1).")
        if _close(w, ref, 1e-6):
            continue
        if _close(-w, ref, 1e-6):
            fail(label, "Your weights have the wrong sign: fit the features to the actions as they are "
                        "(Φ w ≈ a), not to −a.")
        for perm in ((1, 0, 2), (2, 0, 1), (0, 2, 1), (1, 2, 0), (2, 1, 0)):
            if _close(w[list(perm)], ref, 1e-6) or _close(w, ref[list(perm)], 1e-6):
                fail(label, "The weights are right but in another order: use the columns (offset, heading, 1), "
                            "in that order.")
        Phi = np.column_stack([states, np.ones(len(states))])
        if np.sum((Phi @ w - actions) ** 2) > np.sum((Phi @ ref - actions) ** 2) * (1 + 1e-6) + 1e-12:
            fail(label, "Your weights do not minimise the squared error ‖Φ w − a‖² on these demonstrations: "
                        "solve it with np.linalg.lstsq(Phi, actions, rcond=None).")
        fail(label, "Your weights differ from the least-squares solution on (offset, heading, 1).")
    passed(label, "Your clone's weights match least squares on the demonstrations.")


# ---------------------------------------------------------------------------
# Exercise 6.2: clone_actions, the clone's steering on every demonstrated state.
#
# 6.2 and 6.3 are judged on their own: a value that is right for the weights the student's own
# fit_clone returns passes, so a wrong Exercise 6.1 does not cost these points a second time.

def _own_weights(fit_clone):
    """The weights the student's ``fit_clone`` returns on the demos, or None if there are not 3 of them.

    ``NotImplementedError`` (the blank stub) propagates; any other crash counts as "no weights"."""
    if fit_clone is None or not callable(fit_clone):
        return None
    demos = demo_data()
    try:
        w = np.asarray(fit_clone(demos.states.copy(), demos.actions.copy()), dtype=float)
    except NotImplementedError:
        raise
    except Exception:  # noqa: BLE001 - a broken fit_clone is Exercise 6.1's business
        return None
    if w.shape != (3,) or not np.all(np.isfinite(w)):
        return None
    return w


def _weights_to_judge(fit_clone):
    """``(reference weights, the student's own weights or None if they equal the reference or are unusable)``."""
    demos = demo_data()
    ref = _reference_fit(demos.states, demos.actions)
    own = _own_weights(fit_clone)
    if own is not None and _close(own, ref, 1e-9):
        own = None
    return ref, own


_OWN_NOTE = ("They are right for the weights your fit_clone returns; those are not the least-squares "
             "weights yet (see Exercise 6.1), so your numbers will change once 6.1 passes.")


def _require_or_explain(value, label, fit_clone):
    """``require`` the answer; if it is missing because fit_clone returns unusable weights, say so."""
    if value is None and fit_clone is not None:
        if _own_weights(fit_clone) is None:   # raises NotImplementedError on the blank stub
            fail(label, "There is no answer yet, and your fit_clone does not return 3 numbers on the "
                        "demonstrations, so Φ @ w cannot run: make Exercise 6.1 pass first.")
    require(value, label)


def check_clone_actions(clone_actions, fit_clone=None) -> None:
    """Exercise 6.2: ``clone_actions`` is φ(s_i) · w for every demonstrated state, with the fitted w.

    Given the student's ``fit_clone``, a result that is right for *its* weights passes too."""
    from ..bc import EXPERT_GAINS

    label = "Exercise 6.2"
    _require_or_explain(clone_actions, label, fit_clone)
    demos = demo_data()
    out = _as_array(label, clone_actions, "clone_actions")
    Phi = np.column_stack([demos.states, np.ones(len(demos))])
    w_ref, w_own = _weights_to_judge(fit_clone)
    ref = Phi @ w_ref
    if out.shape != ref.shape:
        if out.size == ref.size:
            fail(label, f"clone_actions has shape {out.shape}; make it a flat array, one value per state.")
        fail(label, f"clone_actions holds {out.size} numbers, but there are {len(demos)} demonstrated "
                    "states: predict one steering value for each of them.")
    if _close(out, ref, 1e-6):
        passed(label, "These are your clone's actions on the demonstrated states.")
        return
    if w_own is not None and _close(out, Phi @ w_own, 1e-6):
        passed(label, "These are your clone's actions on the demonstrated states. " + _OWN_NOTE)
        return
    if _close(out, np.asarray(demos.actions, dtype=float), 1e-9):
        fail(label, "Those are the expert's recorded actions (the labels); compute what your clone would do, "
                    "Φ w with your fitted w.")
    if _close(out, Phi @ EXPERT_GAINS, 1e-9):
        fail(label, "You used the expert's true gains. Behavior cloning does not know them: use the weights "
                    "w your fit_clone found.")
    if _close(out, -ref, 1e-6) or (w_own is not None and _close(out, -(Phi @ w_own), 1e-6)):
        fail(label, "Wrong sign: the clone's steering is Φ w, not −Φ w.")
    w2, *_ = np.linalg.lstsq(demos.states, demos.actions, rcond=None)
    if _close(out, demos.states @ w2, 1e-6):
        fail(label, "This clone has no bias term: fit and predict with the three features (offset, heading, 1).")
    fail(label, "Fit w = fit_clone(demos.states, demos.actions), build Φ with columns (offset, heading, 1), "
                "and multiply: clone_actions = Φ @ w.")


# ---------------------------------------------------------------------------
# Exercise 6.3: rmse_off_band, a number.

def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def _errors(states, w):
    from ..bc import expert_action, lane_features

    return lane_features(states) @ w - expert_action(states)


def check_rmse_off_band(value, fit_clone=None) -> None:
    """Exercise 6.3: the RMS steering error of the clone on ``lecture5.bc.off_lane_states()``.

    Given the student's ``fit_clone``, the error of the clone with *its* weights passes too."""
    from ..bc import off_lane_states

    label = "Exercise 6.3"
    _require_or_explain(value, label, fit_clone)
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        fail(label, f"expected a single number, got {type(value).__name__}.")
    x = float(value)
    if not math.isfinite(x):
        fail(label, "expected a finite number.")
    demos = demo_data()
    w_ref, w_own = _weights_to_judge(fit_clone)

    def near(y):
        return abs(x - y) <= 1e-3 * max(abs(y), 1e-9)

    if near(_rms(_errors(off_lane_states(), w_ref))):
        passed(label, "Off the lane the clone's error is far larger than on the demos: it was never shown "
                      "what the expert does there.")
        return
    if w_own is not None and near(_rms(_errors(off_lane_states(), w_own))):
        passed(label, "This is the held-out error of your clone. " + _OWN_NOTE)
        return
    Phi = np.column_stack([demos.states, np.ones(len(demos))])
    for w in [w_ref] + ([w_own] if w_own is not None else []):
        off = _errors(off_lane_states(), w)
        on = _errors(demos.states, w)
        if near(_rms(on)) or near(_rms(Phi @ w - demos.actions)):
            fail(label, "That is the error on the demonstrated states, where the clone was trained. The "
                        "question asks about the held-out states beyond the lane edge (test_states).")
        if near(float(np.mean(off ** 2))):
            fail(label, "That is the mean squared error: take its square root (RMS).")
        if near(float(np.mean(np.abs(off)))):
            fail(label, "That is the mean absolute error; the exercise asks for the root of the mean of the "
                        "squares.")
        if near(abs(float(np.mean(off)))):
            fail(label, "That is the mean of the signed errors: square them before averaging.")
    fail(label, "Compare your clone's steering with l5.expert_action on test_states, then take "
                "sqrt(mean(difference²)).")


# ---------------------------------------------------------------------------
# Chapter question.

_QUIZ = "80e24f9eebe3cd90"  # answer_hash of the right letter
_QUIZ_HINTS = {
    "a": "Using a neural network or a linear model is a choice of function class; RL methods use both. "
         "The difference lies in what signal the learner gets.",
    "b": "BC never looks at a reward, not even a learned one: its loss compares the clone's action with the "
         "expert's, state by state.",
    "d": "Neither needs the transition model p(s'|s, a); and BC does use data, the expert's. Think about what "
         "each learner is told about how good its behaviour is.",
}
_QUIZ_EXPLANATION = (
    "BC is supervised regression: inputs are the states the expert visited, labels are the expert's actions, "
    "and the loss is the mismatch between them. The reward r never enters, so BC cannot tell a harmless "
    "mismatch from a fatal one, and it learns only on the expert's state distribution. RL optimises the "
    "expected return from rewards collected by running its own policy.")


def check_quiz(answer) -> None:
    """Chapter 6 question: the precise difference between BC and RL."""
    check_choice(answer, label="Chapter 6 question", answer=_QUIZ, hints=_QUIZ_HINTS,
                 explanation=_QUIZ_EXPLANATION)

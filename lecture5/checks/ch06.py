"""Self-checks of chapter 6 (behavior cloning by least squares).

Each check passes, or raises :class:`~lecture5.checks.CheckFailed` with a hint
naming the likely mistake. No message contains an expected value: the
references are computed here from the library and only compared, never shown.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from ..cloning import fit_bc, lane_features
from ..lane import demo_data, expert_action, off_lane_states
from . import Case, Library, Mistake, as_array, as_number, check_choice, check_function, check_value, close, fail
from . import check_personal, answer_hash, normalize_choice, passed, require

__all__ = ["check_fit_clone", "check_clone_faults", "check_rmse_off_band", "check_quiz", "check_my_weight"]

_close = partial(close, tol=1e-6)
#: Exercise 6.1 is about numpy: any call into lecture5 fails it.
_NUMPY_ONLY = Library(advice="write it with numpy only, that is the exercise.")


def _phi(states):
    return np.column_stack([states, np.ones(len(states))])


# ---------------------------------------------------------------------------
# Exercise 6.1: fit_clone(states, actions) -> w of shape (3,).

def _fit_cases():
    rng = np.random.default_rng(61)
    S = np.column_stack([rng.uniform(-0.5, 0.5, 12), rng.uniform(-0.1, 0.1, 12)])
    demos = demo_data()
    return [Case("fit_clone", (S, S @ np.array([0.7, -1.9]) + 0.25), prefix=""),
            Case("fit_clone", (demos.states, demos.actions), prefix="")]


def _sse(w, states, actions):
    return float(np.sum((_phi(states) @ w - actions) ** 2))


_PERMUTATIONS = ((1, 0, 2), (2, 0, 1), (0, 2, 1), (1, 2, 0), (2, 1, 0))

_FIT_MISTAKES = [
    Mistake(lambda w, *_: f"fit_clone returned an array of shape {w.shape}; return a flat vector of 3 weights "
                          "(np.linalg.lstsq returns a tuple: keep only its first element).",
            test=lambda w, S, a: w.ndim != 1),
    Mistake("You returned 2 weights. The expert also holds a steady counter-steer against the crosswind: add "
            "a constant column of ones (the bias) to your features.", test=lambda w, S, a: w.shape == (2,)),
    Mistake("You returned 1 weight: the expert steers on both the offset and the heading, and holds a constant "
            "counter-steer; use all three features (offset, heading, 1).", test=lambda w, S, a: w.shape == (1,)),
    Mistake(lambda w, *_: f"fit_clone returned {w.size} weights; expected one per feature (offset, heading, 1).",
            test=lambda w, S, a: w.shape != (3,)),
    Mistake("Your weights have the wrong sign: fit the features to the actions as they are (Φ w ≈ a), not to −a.",
            lambda S, a: -fit_bc(lane_features(S), a)),
    Mistake("The weights are right but in another order: use the columns (offset, heading, 1), in that order.",
            test=lambda w, S, a: any(_close(w[list(p)], fit_bc(lane_features(S), a)) or _close(w, fit_bc(lane_features(S), a)[list(p)])
                                     for p in _PERMUTATIONS)),
    Mistake("Your weights do not minimise the squared error ‖Φ w − a‖² on these demonstrations: solve it with "
            "np.linalg.lstsq(Phi, actions, rcond=None).",
            test=lambda w, S, a: _sse(w, S, a) > _sse(fit_bc(lane_features(S), a), S, a) * (1 + 1e-6) + 1e-12),
]


def check_fit_clone(fit_clone) -> None:
    """Exercise 6.1: ``fit_clone(states, actions)`` returns the least-squares weights on (offset, heading, 1)."""
    check_function("Exercise 6.1", fit_clone, name="fit_clone", cases=_fit_cases(), reference=lambda S, a: fit_bc(lane_features(S), a),
                   mistakes=_FIT_MISTAKES, convert=as_array, compare=_close, library=_NUMPY_ONLY,
                   otherwise="Your weights differ from the least-squares solution on (offset, heading, 1).",
                   success="Your clone's weights match least squares on the demonstrations.")


# ---------------------------------------------------------------------------
# Exercise 6.3 is judged on its own: a value that is right for the weights the student's own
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
    """``(reference weights, the student's own weights)``: the latter None if unusable or equal to the former."""
    demos = demo_data()
    ref = fit_bc(lane_features(demos.states), demos.actions)
    own = _own_weights(fit_clone)
    if own is not None and close(own, ref):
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


def _either(w_ref, w_own, value_of):
    """The answers ``value_of(w)`` for the least-squares weights and, if usable, the student's own."""
    return [(lambda: value_of(w_ref), ""), (lambda: None if w_own is None else value_of(w_own), _OWN_NOTE)]


# ---------------------------------------------------------------------------
# Exercise 6.2: panel_faults, which clone of the figure has which bug.

_PANELS = ("A", "B", "C")
#: answer_hash of each panel's label, salted with the panel's own label.
_FAULTS = {"A": "ed25f424f7539a6c", "B": "156086d3af675a14", "C": "fc6be30cded7d959"}
_LOOKS = {  # what a clone with each label looks like in its panel
    "none": "a clone fitted and used correctly copies the expert up to the hand wobble, which no function of "
            "the state predicts: its points lie in a thin band along the diagonal",
    "bias": "without the column of ones a clone cannot hold the expert's steady counter-steer against the "
            "crosswind (the third expert weight): it steers 0 where the expert steers that constant, so every "
            "point sits about the same distance off the diagonal, a thin cloud parallel to it",
    "swap": "with the columns exchanged the heading's large weight multiplies the offset, and offsets are "
            "many times larger than headings (see the figure of the demonstrated states): the clone steers "
            "far harder than the expert ever does, and its points scatter high above and far below the diagonal",
}


def _panel_label(label, panel):
    return f"{label} panel {panel}"


def _fault_text(panel, fault, right):
    if right:
        return f"panel {panel} is '{fault}': {_LOOKS[fault]}."
    return f"panel {panel} is not '{fault}': {_LOOKS[fault]}. Is that what panel {panel} shows?"


def check_clone_faults(panel_faults) -> None:
    """Exercise 6.2: ``panel_faults`` maps each panel of the figure to its bug ("bias", "swap" or "none").

    Each panel's label is checked against its own salted hash; the feedback says, for a wrong
    label, what a clone with that label would look like, never which panel shows it."""
    label = "Exercise 6.2"
    require(panel_faults, label)
    if type(panel_faults) is not dict:
        fail(label, 'panel_faults must be a dict such as {"A": ..., "B": ..., "C": ...}, got '
                    f"{type(panel_faults).__name__}.")
    got = {}
    for key, value in panel_faults.items():
        if type(key) is not str or type(value) is not str:
            fail(label, 'the panels ("A", "B", "C") and their labels ("bias", "swap", "none") are strings.')
        got[key.strip().upper()] = normalize_choice(value)
    if sorted(got) != list(_PANELS) or len(panel_faults) != len(_PANELS):
        fail(label, f"panel_faults needs exactly the keys \"A\", \"B\" and \"C\"; got {sorted(panel_faults)}.")
    for panel, fault in got.items():
        if fault not in _LOOKS:
            fail(label, f"panel {panel}: {panel_faults[panel]!r} is not a label; use \"bias\", \"swap\" or \"none\".")
    if len(set(got.values())) != len(_PANELS):
        fail(label, "each label belongs to exactly one panel: one clone is right, one has no bias, one is swapped.")
    right = {p: answer_hash(got[p], salt=_panel_label(label, p)) == _FAULTS[p] for p in _PANELS}
    texts = [_fault_text(p, got[p], right[p]) for p in _PANELS]
    if all(right.values()):
        passed(label, " ".join(t[0].upper() + t[1:] for t in texts))
        return
    fail(label, " ".join(t[0].upper() + t[1:] for p, t in zip(_PANELS, texts) if not right[p])
         + f" ({sum(right.values())} of 3 panels right.)")


def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def _errors(states, w):
    return lane_features(states) @ w - expert_action(states)


def _rmse_mistakes(weights):
    """The usual slips of Exercise 6.3, for each of the weights the answer may be based on."""
    demos = demo_data()
    out = []
    for w in weights:
        off = _errors(off_lane_states(), w)
        out += [
            Mistake("That is the error on the demonstrated states, where the clone was trained. The question "
                    "asks about the held-out states beyond the lane edge (test_states).",
                    test=lambda x, w=w: _near(x, _rms(_errors(demos.states, w)))
                    or _near(x, _rms(_phi(demos.states) @ w - demos.actions))),
            Mistake("That is the mean squared error: take its square root (RMS).",
                    lambda off=off: float(np.mean(off ** 2))),
            Mistake("That is the mean absolute error; the exercise asks for the root of the mean of the squares.",
                    lambda off=off: float(np.mean(np.abs(off)))),
            Mistake("That is the mean of the signed errors: square them before averaging.",
                    lambda off=off: abs(float(np.mean(off)))),
        ]
    return out


def _near(x, y):
    return abs(x - y) <= 1e-3 * max(abs(y), 1e-9)


def check_rmse_off_band(value, fit_clone=None) -> None:
    """Exercise 6.3: the RMS steering error of the clone on ``lecture5.lane.off_lane_states()``.

    Given the student's ``fit_clone``, the error of the clone with *its* weights passes too."""
    label = "Exercise 6.3"
    _require_or_explain(value, label, fit_clone)
    w_ref, w_own = _weights_to_judge(fit_clone)
    answers = _either(w_ref, w_own, lambda w: _rms(_errors(off_lane_states(), w)))
    answers = [(answers[0][0], "Off the lane the clone's error is far larger than on the demos: it was never "
                               "shown what the expert does there."),
               (answers[1][0], "This is the held-out error of your clone. " + _OWN_NOTE)]
    check_value(label, value, convert=as_number, answers=answers, compare=_near,
                mistakes=_rmse_mistakes([w for w in (w_ref, w_own) if w is not None]),
                otherwise="Compare your clone's steering with l5.expert_action on test_states, then take "
                          "sqrt(mean(difference²)).")


# ---------------------------------------------------------------------------
# Chapter question.

_QUIZ = "9395d2cf01401250"  # answer_hash of the right letter
_QUIZ_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "Right. BC is supervised regression: inputs are the expert's states, labels the expert's actions, "
         "the loss their mismatch. The reward never enters, even when it was logged, so BC cannot tell a "
         "harmless mismatch from a fatal one. Methods that weigh actions by what they earn (RL, or "
         "reward-weighted variants of imitation) are something else.",
    "b": "Weighting pairs by reward is a different method (reward-weighted regression). Plain BC gives every "
         "demonstrated pair the same weight: it copies, it does not judge.",
    "c": "At test time there is no reward to feed in before acting, and BC's input is the state alone: it "
         "maps states to the expert's actions.",
    "d": "That would be policy evaluation followed by a selection, an RL-style step. BC does neither: it "
         "never computes a value.",
}


def check_quiz(answer) -> None:
    """Chapter 6 question: the precise difference between BC and RL."""
    check_choice(answer, label="Chapter 6 question", answer=_QUIZ, feedback=_QUIZ_FEEDBACK)

# ---------------------------------------------------------------------------
# Exercise 6.4: now yours -- a one-weight least-squares clone a = w·s, fitted by hand.

def _ls_weight(n):
    return sum(s * a for s, a in zip(n.s, n.a)) / sum(s * s for s in n.s)


_WEIGHT_MISTAKES = [
    ("You divided the sum of the actions by the sum of the states; least squares weights each pair by its "
     "state: w = Σ s·a / Σ s².", lambda n: sum(n.a) / sum(n.s) if sum(n.s) else None),
    ("You averaged the ratios a/s; least squares minimises Σ (a − w·s)², whose minimum is Σ s·a / Σ s².",
     lambda n: sum(a / s for s, a in zip(n.s, n.a)) / len(n.s)),
    ("Your fraction is upside down: w = Σ s·a / Σ s².", lambda n: sum(s * s for s in n.s) / sum(s * a for s, a in zip(n.s, n.a))),
    ("The denominator is the sum of the squared states Σ s², not the sum of the states.",
     lambda n: sum(s * a for s, a in zip(n.s, n.a)) / sum(n.s) if sum(n.s) else None),
    ("Check the sign: the expert steers against the offset, so w should have the sign of Σ s·a.",
     lambda n: -_ls_weight(n)),
]


def check_my_weight(w_mine) -> None:
    """Now yours: the least-squares weight of a = w·s for the student's three demonstrations (3 decimals)."""
    check_personal(w_mine, label="Exercise 6.4", item="least_squares", answer=_ls_weight, mistakes=_WEIGHT_MISTAKES,
                   otherwise="Set the derivative of Σ (a − w·s)² to zero and solve for w; the check compares "
                             "to 3 decimals.",
                   explanation="The normal equation with one feature: Σ s·(a − w·s) = 0.")

"""Self-checks of chapter 8 (measuring the cliff).

Each check passes, or raises :class:`~lecture5.checks.CheckFailed` with a hint
that names the likely mistake. No message contains an expected value: the
Monte Carlo checks compare with the closed form J(ε, H) internally and report
only *what kind* of difference they see (a direction, never a number).
"""

from __future__ import annotations

import math

import numpy as np

from ..compounding import cliff_cost_std, expected_cliff_cost
from . import (check_personal, Case, CheckFailed, Mistake, as_number, call_student, check_choice, check_prediction as commit_check, check_function, fail, passed,
               require)

__all__ = ["check_mc_cliff_cost", "check_lab", "check_prediction", "check_step_argument", "check_summed_bound",
           "check_question", "Z_TOL", "check_my_bound", "check_my_last_step"]

#: How many standard errors a Monte Carlo mean may be away from the closed form.
Z_TOL = 4.5
#: Accepted range of (student sem) / (exact std / √n).
SEM_RATIO = (0.7, 1.4)

_CASES = [(0.1, 5, 20000, 1), (0.02, 50, 20000, 0), (0.3, 30, 5000, 2)]


def _pair(label, out, what):
    """The (mean, sem) a Monte Carlo function returned, as two finite floats."""
    if out is None:
        fail(label, f"{what} returned None: did you forget the `return` statement?")
    if not isinstance(out, (tuple, list)) or len(out) != 2:
        fail(label, f"{what} must return a pair (mean, sem); got {type(out).__name__} {out!r:.60}.")
    try:
        mean, sem = float(out[0]), float(out[1])
    except (TypeError, ValueError):
        fail(label, f"{what} must return two numbers (mean, sem); got {out!r:.80}.")
    if not (math.isfinite(mean) and math.isfinite(sem)):
        fail(label, f"{what} returned a non-finite number ({mean!r}, {sem!r}).")
    return mean, sem


def _near(value, target, scale):
    return abs(value - target) <= Z_TOL * scale + 1e-9 * max(1.0, abs(target))


def _diagnose_mean(mean, epsilon, horizon, scale):
    """A hint for a Monte Carlo mean that disagrees with J(ε, H), or None if it agrees."""
    exact = expected_cliff_cost(epsilon, horizon)
    if _near(mean, exact, scale):
        return None
    p_slip = 1.0 - (1.0 - epsilon) ** horizon
    if _near(mean, epsilon * horizon, scale):
        return ("your mean matches the naive ε·H: that counts a mistake only when it happens. In this model "
                "a policy that slipped stays off, and every later step costs 1 as well.")
    if _near(mean, p_slip, scale) and horizon > 1:
        return ("you charge 1 only for the step at which the policy slips. Once it is off it stays off, "
                "and every step spent off (the slip step and all later ones) costs 1.")
    if mean >= 0.97 * horizon and exact < 0.9 * horizon:
        return ("almost every episode costs H: is the 'lost' (off-distribution) flag reset to False at the "
                "start of each episode? Each episode starts on the expert's distribution.")
    if _near(mean, exact - p_slip, scale):  # = J(ε, H − 1)
        return ("off by one, one lost step too few per episode: either your loop runs H − 1 steps "
                "(range(1, H) instead of range(1, H + 1)), or the step at which the policy slips is not "
                "charged. That step is already off the expert's states: decide 'slip or not' first, then "
                "charge the step if the policy is off.")
    if _near(mean, expected_cliff_cost(epsilon, horizon + 1), scale):
        return "one step too many: an episode has the steps t = 1, ..., H, that is exactly H steps."
    side = "high" if mean > exact else "low"
    return (f"your mean is too {side}: more than {Z_TOL} standard errors away from the model's expected cost. "
            "Walk through one episode by hand: slip with probability ε at each step while on the expert's "
            "states, stay off once off, and add 1 for every step spent off.")


def _diagnose_sem(sem, n_episodes, std):
    """A hint for a standard error that is not std/√n, or None if it is plausible."""
    expected = std / math.sqrt(n_episodes)
    if expected == 0.0:
        return None if abs(sem) <= 1e-9 else "every episode has the same cost here, so the standard error is 0."
    if sem <= 0:
        return "your standard error is not positive: it is the sample std of the per-episode costs divided by √n."
    ratio = sem / expected
    if ratio > math.sqrt(n_episodes) / 2:
        return ("your sem looks like the standard deviation of the episode costs itself: the standard error "
                "of a mean of n episodes is that std divided by √n.")
    if ratio < 2.0 / math.sqrt(n_episodes):
        return "your sem is far too small: divide the std by √n, not by n."
    if not SEM_RATIO[0] <= ratio <= SEM_RATIO[1]:
        return ("your sem is not the std of the per-episode costs divided by √n. Keep one cost per episode "
                "in an array, then np.std(costs, ddof=1) / np.sqrt(n_episodes).")
    return None


def _run(label, mc_cliff_cost, epsilon, horizon, n, seed, **spy):
    """``(mean, sem, what)`` of one call ``mc_cliff_cost(epsilon, horizon, n, rng)``."""
    what = f"mc_cliff_cost({epsilon}, {horizon}, {n}, rng)"
    out = call_student(label, mc_cliff_cost, epsilon, horizon, n, np.random.default_rng(seed), what=what, **spy)
    return (*_pair(label, out, what), what)


def check_mc_cliff_cost(mc_cliff_cost) -> None:
    """Check ``mc_cliff_cost(epsilon, horizon, n_episodes, rng) -> (mean, sem)`` against the closed form."""
    label = "Exercise 8.1"
    require(mc_cliff_cost, label)
    _run(label, mc_cliff_cost, 0.05, 20, 200, 5, modules=("lecture5",),
         advice="Simulate the episodes yourself.")
    runs = [_run(label, mc_cliff_cost, 0.1, 5, 2000, seed) for seed in (7, 7, 8)]
    if runs[0] != runs[1]:
        fail(label, f"{runs[0][2]} gave different results for the same seed: draw every random number from "
                    "the `rng` argument (rng.random(...)), not from np.random.* or a new generator.")
    if runs[0] == runs[2]:
        fail(label, "two different seeds gave the very same result: use the `rng` you are given, do not make "
                    "your own generator inside the function.")
    for epsilon, horizon, n, seed in _CASES:
        mean, sem, what = _run(label, mc_cliff_cost, epsilon, horizon, n, seed)
        std = cliff_cost_std(epsilon, horizon)
        hint = _diagnose_mean(mean, epsilon, horizon, std / math.sqrt(n)) or _diagnose_sem(sem, n, std)
        if hint:
            fail(label, f"on {what}: {hint}")
    for epsilon, horizon, want in ((0.0, 10, 0.0), (1.0, 7, 7.0)):
        mean, sem, what = _run(label, mc_cliff_cost, epsilon, horizon, 50, 3)
        if abs(mean - want) > 1e-9 or abs(sem) > 1e-9:
            kind = "never slips, so every episode" if epsilon == 0 else "slips at the first step, so every episode"
            fail(label, f"{what}: with ε = {epsilon} the policy {kind} costs the same; check your mean and "
                        "make the sem 0 (no spread).")
    passed(label, f"agrees with the closed form within {Z_TOL} standard errors on every case, "
                  "its sem is std/√n, and it is reproducible from the rng.")


def check_lab(horizons, means, sems, epsilon, n_episodes) -> None:
    """Check the code lab's measured curve: one (mean, sem) per horizon, consistent with J(ε, H)."""
    label = "Code lab 3"
    require(means, label)
    require(sems, label)
    try:
        m = np.asarray(means, dtype=float).reshape(-1)
        s = np.asarray(sems, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        fail(label, "means and sems must be arrays (or lists) of numbers.")
    if m.size != len(horizons) or s.size != len(horizons):
        fail(label, f"need one mean and one sem per horizon ({len(horizons)} of each); "
                    f"got {m.size} means and {s.size} sems.")
    if not (np.isfinite(m).all() and np.isfinite(s).all()):
        fail(label, "some means or sems are not finite numbers.")
    H = np.asarray(horizons, dtype=float)
    if np.allclose(m, epsilon * H ** 2, rtol=1e-6):
        fail(label, "your means are the bound ε·H², a prediction, not a measurement: run your mc_cliff_cost.")
    if np.allclose(m, epsilon * H, rtol=1e-6):
        fail(label, "your means are the naive ε·H, a prediction, not a measurement: run your mc_cliff_cost.")
    for h, mean, sem in zip(horizons, m.tolist(), s.tolist()):
        std = cliff_cost_std(epsilon, int(h))
        hint = _diagnose_mean(mean, epsilon, int(h), std / math.sqrt(n_episodes)) or \
            _diagnose_sem(sem, n_episodes, std)
        if hint:
            fail(label, f"at H = {h}: {hint}")
    if all(abs(mean - expected_cliff_cost(epsilon, int(h))) < 1e-9 for h, mean in zip(horizons, m.tolist())):
        fail(label, "your means are exactly the closed form: the lab asks for a measurement, made with your "
                    "own mc_cliff_cost.")
    passed(label, "every measured point sits within its error bar budget of the exact curve.")


# ---------------------------------------------------------------------------
# Prediction 8: the growth from H = 50 to H = 200, predicted before measuring

_PREDICTION = "c3c010eb75a74a1c"
_PREDICTION_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "4× is what you get by counting mistakes only (ε·H). In this model a slip leaves the policy lost, "
         "and every later step costs too, so the cost grows faster than H.",
    "b": "16× is the ratio of the bound ε·H². The bound describes the growth while εH ≪ 1; at ε = 0.02 the "
         "horizon 200 has εH = 4. Can a step ever cost more than 1?",
    "c": "The ε·H² bound (Ross & Bagnell 2010) predicts 16×, and it is the right picture while εH ≪ 1: a "
         "slip then leaves most of the episode to be lost. But the cost can never exceed H: at εH = 4 "
         "almost every episode is lost early, and each extra step adds about 1, so the curve bends back "
         "towards linear growth. The measurements below show where between 4× and 16× it lands.",
    "d": "Lost steps are not free: each step spent off the expert's states costs 1, and a longer episode "
         "has more of them.",
}


def check_prediction(answer_growth) -> None:
    """Prediction 8: how the cost grows from H = 50 to H = 200 at ε = 2 %."""
    commit_check(answer_growth, label="Prediction 8", answer=_PREDICTION, feedback=_PREDICTION_FEEDBACK)


# ---------------------------------------------------------------------------
# Exercise 8.3: the bound, derived

_STEP = "281fd990a7cc9733"
_STEP_FEEDBACK = {
    "a": "The coins are independent, but the events \"slip at step k\" overlap: an episode can slip at "
         "step 2 and again at step 5. Adding their chances counts such episodes twice, so the sum is only "
         "an upper bound. Try ε = 0.5 and t = 2.",
    "b": "Once lost, the clone stays lost, but only a clone that is still on can slip: step k adds "
         "ε·(1−ε)^(k−1) to the chance of being lost, not ε. Try ε = 0.5 and t = 2.",
    "c": "Lost at step t means that at least one of the first t coins came up \"slip\", and the chance of "
         "a union of events is at most the sum of their chances: t coins of chance ε each give at most εt. "
         "It is equality only for t = 1, and loose once εt nears 1, where it even exceeds 1.",
    "d": "(1−ε)^t ≥ 1 − ε holds only for t ≤ 1: the chance of still being on shrinks with every step. "
         "The inequality to justify is about 1 − (1−ε)^t, the chance of being lost, growing at most "
         "linearly in t.",
}


def check_step_argument(answer_step) -> None:
    """Exercise 8.3a: why 1 − (1−ε)^t ≤ εt."""
    check_choice(answer_step, label="Exercise 8.3a", answer=_STEP, feedback=_STEP_FEEDBACK)


def _summed(epsilon, horizon):
    return epsilon * horizon * (horizon + 1) / 2


_SUM_CASES = [(0.02, 50), (0.1, 1), (0.001, 1000), (0.3, 7), (0.0, 20)]
_SUM_MISTAKES = [
    Mistake("that is ε·H², the looser bound that comes after this sum. Add up εt for t = 1, …, H.",
            compute=lambda e, h: e * h * h),
    Mistake("that is ε·H²/2: close for long episodes, but the sum 1 + 2 + … + H is H(H+1)/2, not H²/2.",
            compute=lambda e, h: e * h * h / 2),
    Mistake("the sum starts one step too early or ends one step too soon: the steps are t = 1, …, H.",
            compute=lambda e, h: e * h * (h - 1) / 2),
    Mistake("that counts each step's chance of a slip, ε·H, not the chance of being lost by step t.",
            compute=lambda e, h: e * h),
    Mistake("that is the exact model cost J(ε, H), not the sum of the per-step bounds εt.",
            compute=lambda e, h: float(expected_cliff_cost(e, h)) if e > 0 else None),
]


def check_summed_bound(summed_bound) -> None:
    """Exercise 8.3b: Σ_{t=1}^{H} ε·t in closed form."""
    cases = [Case(f"summed_bound({e}, {h})", (e, h)) for e, h in _SUM_CASES]
    check_function("Exercise 8.3b", summed_bound, name="summed_bound", cases=cases, reference=_summed,
                   mistakes=_SUM_MISTAKES, convert=as_number,
                   otherwise="add up the per-step bound εt of part a) over the steps t = 1, …, H.",
                   success="the per-step bounds add up to a quadratic in H, and since H + 1 ≤ 2H it is at "
                           "most ε·H².")


# ---------------------------------------------------------------------------
# Question 8: the model applied to a new clone

_QUESTION = "a105619b2230cc7d"
_QUESTION_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "εH = 0.1 is the expected number of slips, but a slip is not one bad step: the clone stays lost "
         "for every step that is left.",
    "b": "ε·H² is an upper bound. It charges every slip the whole episode, as if it happened at the very "
         "first step; a slip at a random step leaves only about half of it.",
    "c": "With εH = 0.1 about nine episodes in ten never slip at all (0.999^100 ≈ 0.9), so the clone is "
         "far from lost from the start.",
    "d": "While εH ≪ 1 the chance of being lost at step t is close to εt, and adding it up gives about "
         "εH²/2 = 5 steps: a slip, when it comes, lands on average halfway through and costs the rest.",
}


def check_question(answer) -> None:
    """Chapter 8 question: the expected cost of a clone with ε = 0.001 over H = 100 steps."""
    check_choice(answer, label="Chapter 8 question", answer=_QUESTION, feedback=_QUESTION_FEEDBACK)

# ---------------------------------------------------------------------------
# Exercise 8.4: now yours -- the student's own (ε, H).

def _my_bound(n):
    return n.epsilon * n.horizon * (n.horizon + 1) / 2


def _my_last_step(n, horizon=None):
    return 1 - (1 - n.epsilon) ** (n.horizon if horizon is None else horizon)


_BOUND_MISTAKES = [
    ("That is ε·H², the looser last link of the chain; the summed bound adds ε·t over t = 1, …, H.",
     lambda n: n.epsilon * n.horizon ** 2),
    ("That is ε·H(H−1)/2: the sum runs from t = 1 to H, so it has H terms, the last one ε·H.",
     lambda n: n.epsilon * n.horizon * (n.horizon - 1) / 2),
    ("That is ε·H, the bound of the last step alone; add the bounds of all H steps.",
     lambda n: n.epsilon * n.horizon),
    ("Forgot the halving? 1 + 2 + … + H = H(H+1)/2.", lambda n: n.epsilon * n.horizon * (n.horizon + 1)),
]
_LAST_STEP_MISTAKES = [
    ("That is the probability of still being on the expert's states; the cost is the other part, "
     "1 − (1−ε)^H.", lambda n: (1 - n.epsilon) ** n.horizon),
    ("That is the per-step bound ε·H, not the exact cost of the step.", lambda n: n.epsilon * n.horizon),
    ("Count the coins: at step H the clone has tossed H of them.", lambda n: _my_last_step(n, n.horizon - 1)),
    ("Count the coins: at step H the clone has tossed H of them.", lambda n: _my_last_step(n, n.horizon + 1)),
    ("ε^H is the chance that every coin slipped; being lost needs only one slip.",
     lambda n: n.epsilon ** n.horizon),
]


def check_my_bound(bound_mine) -> None:
    """Now yours: the summed union bound ε·H(H+1)/2 at the student's own (ε, H) (3 decimals)."""
    check_personal(bound_mine, label="Exercise 8.4a", item="slips", answer=_my_bound, mistakes=_BOUND_MISTAKES,
                   otherwise="Add ε·t over t = 1, …, H (the closed form of 8.3b); 3 decimals.")


def check_my_last_step(cost_mine) -> None:
    """Now yours: the expected cost of step H, 1 − (1−ε)^H, at the student's own (ε, H) (3 decimals)."""
    check_personal(cost_mine, label="Exercise 8.4b", item="slips", answer=_my_last_step,
                   mistakes=_LAST_STEP_MISTAKES,
                   otherwise="The cost of step t is the chance that at least one of its t coins slipped; "
                             "3 decimals.",
                   explanation="Compare it with ε·H: the per-step bound is close only while ε·H is small.")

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
from . import (CheckFailed, answer_hash, as_number, call_student, check_choice, check_number, fail, passed,
               require)

__all__ = ["check_mc_cliff_cost", "check_lab", "check_ratio", "reveal_model_ratio", "check_question", "Z_TOL"]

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


_RATIO_OK = {"188a6856b12c0983", "a2336d7a91528b48"}  # answer_hash at 1 decimal of the accepted values
_RATIO_HINTS = {
    "386c16e4434b9a49": "That is the ratio of the bound ε·H², a worst-case prediction, not the cost the model "
                        "measures. Compute J(0.02, 200) / J(0.02, 50).",
    "3e76d8b9f3e785e6": "That is the ratio of the naive ε·H: it counts only the mistakes, not the steps spent "
                        "lost after them.",
    "24bdf31a55fae15a": "Upside down: divide the cost at H = 200 by the cost at H = 50.",
    "3c3960009d532d61": "Close, but shifted by one step: the horizons are exactly 50 and 200 steps.",
    "e14a47e78c50d889": "Close, but shifted by one step: the horizons are exactly 50 and 200 steps.",
}


def check_ratio(ratio) -> None:
    """Check the measured growth of the cost from H = 50 to H = 200 at ε = 0.02 (1 decimal)."""
    check_number(ratio, label="Exercise 8.3", answer=_RATIO_OK, decimals=1, hints=_RATIO_HINTS,
                 otherwise="Compute the model's expected cost at H = 200 and at H = 50 (closed form, or your "
                           "Monte Carlo with at least 100 000 episodes), divide, and round to 1 decimal.",
                 explanation="More than the naive 4×, clearly less than the bound's 16×: at H = 200, εH = 4, and "
                             "a clone that is already lost cannot lose more than one step per step.")


def reveal_model_ratio(ratio) -> None:
    """Print the model's growth from H = 50 to 200 (computed by the library) once Exercise 8.3 is right.

    Before that it prints a reminder instead, so the answer of Exercise 8.3 is
    never shown to a student who has not found it. Never raises.
    """
    try:
        ok = ratio is not None and answer_hash(as_number("ratio", ratio), 1, salt="Exercise 8.3") in _RATIO_OK
    except CheckFailed:
        ok = False
    if not ok:
        print("  the model's own ratio appears here once Exercise 8.3 is right.")
        return
    model = expected_cliff_cost(0.02, 200) / expected_cliff_cost(0.02, 50)
    print(f"  the model's cost grows {model:.2f}x (closed form; your Exercise 8.3 gave {float(ratio):.2f})")


_QUESTION = "2c86bfb198c1e2a0"
_QUESTION_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "4× is what you get by counting mistakes only (ε·H). In this model a slip leaves the policy lost, "
         "and every later step costs too, so the cost grows faster than H.",
    "b": "16× is the ratio of the bound ε·H². The bound describes the growth while εH ≪ 1; at ε = 0.02 the "
         "horizon 200 has εH = 4, and the model measures far less than 16× there.",
    "c": "Both numbers matter. The ε·H² bound (Ross & Bagnell 2010) predicts 16×, and it is the right "
         "picture while εH ≪ 1: a slip then leaves most of the episode to be lost. The model measures much "
         "less (your Exercise 8.3), because the cost can never exceed H: at εH = 4 almost every episode is "
         "lost early, and each extra step adds about 1 — the curve has bent back to linear growth.",
    "d": "Lost steps are not free: each step spent off the expert's states costs 1, and a longer episode "
         "has more of them.",
}


def check_question(answer) -> None:
    """Chapter 8 question: the cost from H = 50 to H = 200 at ε = 2 %."""
    check_choice(answer, label="Chapter 8 question", answer=_QUESTION, feedback=_QUESTION_FEEDBACK)

"""Self-checks of chapter 5 (the Bellman idea): the two hand backups, the backup and policy
evaluation code lab, and the chapter question.

A failing check names the likely mistake; no message contains an expected value.
"""

from __future__ import annotations

from dataclasses import replace
from functools import partial

import numpy as np

from .. import evaluation
from ..evaluation import evaluate_exact, evaluation_sweeps
from ..mdp import TabularMDP, hallway, lean_toward_dock, practice_mdp, toward_dock
from . import (check_personal, Case, Library, Mistake, as_vector, check_choice, check_prediction as commit_check, check_function, check_number, close,
               require, with_course_function)

__all__ = ["check_hand_VB", "check_hand_VA", "check_backup", "check_policy_evaluation", "check_quiz",
           "FORBIDDEN_MODULES", "with_correct_backup", "check_my_sweep_B", "check_my_sweep_A"]

#: Library modules the code lab must not call.
FORBIDDEN_MODULES = ("lecture5.evaluation",)

_VB = "72f867f9b054f9e5"
_VB_HINTS = {
    "2153c96d071cbfab": "The +1.0 is the reward of the move from B into the dock: it is collected now, "
                        "so it is not discounted. Only the *next state's value* gets the factor γ.",
    "ae90e1f33ee43932": "The dock's value is 0, but V(B) also counts the reward of the step that gets there.",
    "8167c51b12cdef2d": "The move that arrives at the dock pays +1.0 instead of the step cost.",
    "e519a398ef4bdfca": "The dock is terminal: its value is 0, not +1.0. The +1.0 is the reward of the move.",
}
_VA = "4cea99965cb3ee34"
_VA_HINTS = {
    "e27676079d6e3ac7": "You forgot γ: the value of the next state B is discounted by γ = 0.9.",
    "c26b0e237aba7114": "You discounted the step cost as well. The reward of this step is collected now; "
                        "only V(B) gets the factor γ.",
    "49b037524aef70fa": "You multiplied by γ twice: V(A) = r + γ·V(B), with V(B) as you found it.",
    "f858fd92ce01fb4c": "That is one backup from the initial guess V(B) = 0. Use V(B) from the first part.",
    "6151414728b43170": "The move from B into the dock pays +1.0; V(B) already includes it, so use V(B).",
    "f882c8143cd1af84": "That is V(B). A pays its own step cost before it gets to B.",
}

_QUIZ = "6f661f5a5856c10c"
_QUIZ_FEEDBACK = {  # every option's feedback: why it is wrong, or why it is right
    "a": "The step cost is paid on the move from A to B, so a higher cost must lower V(A).",
    "b": "V(A) = r + γ·V(B): the reward of this step is not discounted, only V(B) is.",
    "c": "The move from B into the dock pays +1.0 instead of a cost, so V(B) is unchanged; A pays the step "
         "cost only once.",
    "d": "V(B) does not change, because B's move into the dock pays +1.0 and no cost. Then one backup gives"
         " V(A) = −0.2 + 0.9 · V(B).",
}

_PREDICTION = "025e3a01c05a50b8"
_PREDICTION_FEEDBACK = {
    "a": "The reward does cross the hallway in nine sweeps, but a robot that can step back makes every "
         "tile's value depend on the tile to its left too. Does a sweep then ever land exactly?",
    "b": "Each sweep multiplies what is left of the error by at most γ, so the values approach the fixed "
         "point geometrically and never reach it exactly; the loop stops when a sweep's change drops below "
         "tol. Run the next cell to count the sweeps.",
    "c": "A sweep uses only the old values of a tile's neighbours, so the reward moves at most one tile per "
         "sweep, whatever the policy.",
    "d": "With γ < 1 no return can exceed r_max/(1 − γ) in size, so the values are finite and the sweeps "
         "cannot drift forever. What happens to the size of each change instead?",
}


def check_prediction(answer_sweeps) -> None:
    """Prediction 5: how many sweeps the stochastic policy needs."""
    commit_check(answer_sweeps, label="Prediction 5", answer=_PREDICTION, feedback=_PREDICTION_FEEDBACK)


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
    check_choice(answer, label="Chapter 5 question", answer=_QUIZ, feedback=_QUIZ_FEEDBACK)


# ---------------------------------------------------------------------------
# Exercise 5.2: bellman_backup(mdp, policy, V, gamma)

def _sweep_in_place(mdp, policy, V, gamma, order):
    V = np.array(V, dtype=float)
    for s in order:
        V[s] = 0.0 if mdp.terminal[s] else sum(
            policy[s, a] * (mdp.R[s, a] + gamma * mdp.P[s, a] @ V) for a in range(mdp.n_actions))
    return V


def _held(values, mdp):
    values = np.array(values, dtype=float)
    values[mdp.terminal] = 0.0
    return values


def _r_pi(mdp, policy):
    return np.einsum("sa,sa->s", policy, mdp.R)


def _P_pi(mdp, policy):
    return np.einsum("sa,sat->st", policy, mdp.P)


_REWARD_MIX = "use r_π(s) = Σ_a π(a|s) r(s, a)."

#: Typical mistakes in one sweep, each given as what it computes from (mdp, policy, V, gamma).
_BACKUP_MISTAKES = [
    Mistake("Your function returns V unchanged: compute and return the new values.", lambda m, p, V, g: V),
    Mistake("You updated V in place, so later states already saw new values of earlier ones. One synchronous "
            "sweep computes every new value from the *old* V: build a new array.",
            lambda m, p, V, g: _sweep_in_place(m, p, V, g, range(m.n_states))),
    Mistake("You updated V in place (from the last state down). One synchronous sweep computes every new "
            "value from the *old* V: build a new array.",
            lambda m, p, V, g: _sweep_in_place(m, p, V, g, range(m.n_states - 1, -1, -1))),
    Mistake("Terminal states must stay at 0: set V_new[mdp.terminal] = 0 after the sweep.",
            lambda m, p, V, g: _r_pi(m, p) + g * _P_pi(m, p) @ V),
    Mistake("You took the last state for the terminal one. Which states are terminal is mdp.terminal: "
            "sweep over every state and hold those at 0.",
            lambda m, p, V, g: np.append((_r_pi(m, p) + g * _P_pi(m, p) @ V)[:-1], 0.0)),
    Mistake("γ is missing: the next state's value is discounted, V ← r_π + γ P_π V.",
            lambda m, p, V, g: _held(_r_pi(m, p) + _P_pi(m, p) @ V, m)),
    Mistake("Your rewards are those of one fixed action. Weight r(s, a) by π(a|s) and sum over the actions: "
            "r_π(s) = Σ_a π(a|s) r(s, a).",
            test=lambda out, m, p, V, g: any(close(out, _held(m.R[:, a] + g * _P_pi(m, p) @ V, m))
                                             for a in range(m.n_actions))),
    Mistake("Your next-state values follow one fixed action. Weight p(s'|s, a) by π(a|s): "
            "P_π(s, s') = Σ_a π(a|s) p(s'|s, a).",
            test=lambda out, m, p, V, g: any(close(out, _held(_r_pi(m, p) + g * m.P[:, a] @ V, m))
                                             for a in range(m.n_actions))),
    *[Mistake(f"You {what} r(s, a) over the actions without the policy's weights; " + _REWARD_MIX,
              lambda m, p, V, g, agg=agg: _held(agg(m.R, axis=1) + g * _P_pi(m, p) @ V, m))
      for agg, what in ((np.mean, "averaged"), (np.sum, "summed"), (np.max, "maximised"))],
    Mistake("You discounted the reward of this step too; only the next state's value gets γ.",
            lambda m, p, V, g: _held(g * (_r_pi(m, p) + _P_pi(m, p) @ V), m)),
]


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
        ("a 3-state MDP whose terminal state is the first one", _terminal_first(), np.array(
            [[0.5, 0.5], [0.7, 0.3], [0.2, 0.8]]), np.array([2.0, 1.0, -1.0]), 0.8),
    ]


def _terminal_first() -> TabularMDP:
    """An MDP whose terminal state is state 0: a sweep that takes the last state for the terminal one fails."""
    return TabularMDP([[[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]], [[0.3, 0.5, 0.2], [0.0, 0.4, 0.6]],
                       [[0.5, 0.0, 0.5], [0.1, 0.9, 0.0]]], [[4.0, 4.0], [1.0, -2.0], [0.5, 3.0]],
                      terminal=[True, False, False])


def _case(call, mdp, args, context):
    """A case of a code-lab function, its result validated as one value per state of ``mdp``."""
    what = f"{call} on {context}"
    return Case(what, (mdp, *args), prefix=f"{what}: ",
                convert=lambda label, out, name: as_vector(label, out, mdp.n_states, name))


def _wrong_states(got, want, mdp, *args):
    bad = [mdp.state_names[s] for s in np.flatnonzero(np.abs(got - want) > 1e-9)]
    return (f"the new values of {', '.join(bad)} do not match "
            "V(s) = Σ_a π(a|s) [r(s, a) + γ Σ_s' p(s'|s, a) V(s')].")


def check_backup(bellman_backup) -> None:
    """Check one synchronous sweep ``bellman_backup(mdp, policy, V, gamma)`` and diagnose mistakes."""
    cases = [_case("bellman_backup", mdp, (policy, V, gamma), f"{name}, γ = {gamma}")
             for name, mdp, policy, V, gamma in _backup_cases()]
    check_function(
        "Exercise 5.2", bellman_backup, name="bellman_backup", cases=cases, reference=evaluation.bellman_backup,
        mistakes=_BACKUP_MISTAKES, otherwise=_wrong_states,
        keep_inputs="your function changed the V it was given. Build a new array; the sweep reads only the "
                    "old values.",
        library=Library(FORBIDDEN_MODULES, advice="write the sweep yourself.", case=cases[2]),
        success="one synchronous sweep, terminal states held at 0, on hallways and on a random MDP.")


# ---------------------------------------------------------------------------
# Exercise 5.3: policy_evaluation(mdp, policy, gamma, tol)

def with_correct_backup(policy_evaluation):
    """``policy_evaluation`` as it runs when the name ``bellman_backup`` in its globals is the course's
    correct backup: so Exercise 5.3 is judged on its sweeping alone, and a slip in 5.2 is not counted twice."""
    return with_course_function(policy_evaluation, "bellman_backup", evaluation.bellman_backup)


def _sweeps_done(out, mdp, policy, gamma, tol):
    """k if ``out`` is the value after a fixed k ≤ 60 sweeps from V = 0, else None."""
    history = evaluation_sweeps(mdp, policy, gamma, n_sweeps=60)
    return next((k for k in range(1, 61) if close(out, history[k])), None)


_EVALUATION_MISTAKES = [
    Mistake("you returned the starting guess. Sweep until the values stop moving.",
            test=lambda out, *args: np.allclose(out, 0.0)),
    Mistake(lambda out, *args: f"your values are those after a fixed {_sweeps_done(out, *args)} sweep(s), short "
                               "of the fixed point. Repeat until the largest change of a sweep is below tol.",
            test=lambda out, *args: _sweeps_done(out, *args) is not None),
]


def _evaluation_cases():
    m10, pm = hallway(10), practice_mdp()
    lean = lean_toward_dock(m10, 0.8)
    exact = evaluate_exact(m10, lean, 0.9)
    cases = [_case("policy_evaluation", mdp, (policy, gamma, 1e-10), f"{name}, γ = {gamma}, tol = 1e-10")
             for name, mdp, policy, gamma in (
                 ("the 10-tile hallway, 'always right'", m10, toward_dock(m10), 0.9),
                 ("the 10-tile hallway, right 80% / left 20%", m10, lean, 0.95),
                 ("a 4-state MDP with random moves", pm, np.array([[0.3, 0.7], [0.6, 0.4], [0.5, 0.5], [1.0, 0.0]]),
                  0.7))]
    loose = replace(_case("policy_evaluation", m10, (lean, 0.9, 0.05), "tol = 0.05"), prefix="", judge=lambda out: (
        "with tol = 0.05 your function still sweeps all the way to the fixed point: stop as soon as the largest "
        "change in one sweep is below tol." if close(out, exact) else None))
    return cases + [loose]


def check_policy_evaluation(policy_evaluation) -> None:
    """Check that ``policy_evaluation`` sweeps to the fixed point V^π (with a correct backup swapped in)."""
    cases = _evaluation_cases()
    spied = replace(cases[1], name=cases[1].name.replace("1e-10", "1e-8"), args=cases[1].args[:3] + (1e-8,))
    check_function(
            "Exercise 5.3", with_correct_backup(require(policy_evaluation, "Exercise 5.3")), name="policy_evaluation",
            cases=cases,
            reference=lambda mdp, policy, gamma, tol: evaluate_exact(mdp, policy, gamma),
            compare=partial(close, tol=1e-7), mistakes=_EVALUATION_MISTAKES,
            otherwise="your values are not the fixed point of the backup (this check runs your function with a "
                      "correct bellman_backup). Check that you start from V = 0, feed each sweep's output into "
                      "the next one, and stop only when max |V_new − V| < tol.",
            library=Library(FORBIDDEN_MODULES, advice="sweep with your own bellman_backup.", case=spied),
            success="your sweeps reach V^π on both hallways and on the random MDP.")

# ---------------------------------------------------------------------------
# Exercise 5.4: now yours -- two synchronous sweeps by hand on the student's own chain A → B → DOCK.

def _sweep1(n):
    """V_1 = r_π from V_0 = 0: (A, B)."""
    return n.step_cost, n.p_right * n.dock_reward + (1 - n.p_right) * n.step_cost


def _sweep2_B(n):
    return n.p_right * n.dock_reward + (1 - n.p_right) * (n.step_cost + n.gamma * _sweep1(n)[1])


def _sweep2_A(n, vb=None, va=None):
    v1a, v1b = _sweep1(n)
    vb = v1b if vb is None else vb
    va = v1a if va is None else va
    return n.p_right * (n.step_cost + n.gamma * vb) + (1 - n.p_right) * (n.step_cost + n.gamma * va)


_SWEEP_B_MISTAKES = [
    ("That is V_1(B), after one sweep: sweep once more, from V_1.", lambda n: _sweep1(n)[1]),
    ("You treated the policy as always stepping right: weight each action's term by its probability.",
     lambda n: n.dock_reward),
    ("A robot that stays on B pays the step cost and then is worth γ·V_1(B), not γ·V_1(A).",
     lambda n: n.p_right * n.dock_reward + (1 - n.p_right) * (n.step_cost + n.gamma * _sweep1(n)[0])),
    ("The dock is terminal and worth 0: the step into it collects the dock's reward and nothing after.",
     lambda n: n.p_right * (n.dock_reward + n.gamma * _sweep1(n)[1])
     + (1 - n.p_right) * (n.step_cost + n.gamma * _sweep1(n)[1])),
]
_SWEEP_A_MISTAKES = [
    ("That is V_1(A), after one sweep: sweep once more, from V_1.", lambda n: _sweep1(n)[0]),
    ("You used the new V_2(B) inside the same sweep: a synchronous sweep computes every new value from the "
     "old V_1.", lambda n: _sweep2_A(n, vb=_sweep2_B(n))),
    ("You treated the policy as always stepping right: the robot stays on A with probability P(stay), "
     "and then it is worth γ·V_1(A).", lambda n: n.step_cost + n.gamma * _sweep1(n)[1]),
    ("A robot that stays on A is worth γ·V_1(A) afterwards, not 0: keep that term.",
     lambda n: n.p_right * (n.step_cost + n.gamma * _sweep1(n)[1]) + (1 - n.p_right) * n.step_cost),
    ("Off by a factor: did you discount the reward collected now? Only the look-ahead V_1(s') gets γ.",
     lambda n: n.gamma * _sweep2_A(n)),
]


def check_my_sweep_B(V2_B) -> None:
    """Now yours: V_2(B) after two synchronous sweeps from V_0 = 0 (3 decimals)."""
    check_personal(V2_B, label="Exercise 5.4a", item="sweeps", answer=_sweep2_B, mistakes=_SWEEP_B_MISTAKES,
                   otherwise="Do sweep 1 from V_0 = 0 for both states, then sweep 2 from those values, each "
                             "new value the average of r(s,a) + γ·V_1(s') over the actions; 3 decimals.")


def check_my_sweep_A(V2_A) -> None:
    """Now yours: V_2(A) after two synchronous sweeps from V_0 = 0 (3 decimals)."""
    check_personal(V2_A, label="Exercise 5.4b", item="sweeps", answer=_sweep2_A, mistakes=_SWEEP_A_MISTAKES,
                   otherwise="V_2(A) averages r(A,a) + γ·V_1(s') over the two actions, with the V_1 of "
                             "sweep 1 (not the new V_2(B)); 3 decimals.",
                   explanation="Two sweeps carried the dock's reward back from B to A.")

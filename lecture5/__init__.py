"""lecture5: the helper library of the Lecture 5 course (MDP basics and imitation learning, part 1).

One module per idea, each free of matplotlib and ipywidgets:

- :mod:`lecture5.mdp` — ``TabularMDP``, the hallway, every policy constructor, input checks
  of policies and states, the practice MDP of chapter 5;
- :mod:`lecture5.returns` — discounted return, rollouts, and chapter 0's hallway trip;
- :mod:`lecture5.evaluation` — Bellman backups, policy evaluation (sweeps, stepper, exact)
  and Monte Carlo value estimates;
- :mod:`lecture5.lane` — the lane-keeping world (one step function), its expert and
  demonstrations, the band, and its one policy type ``LanePolicy``;
- :mod:`lecture5.cliffwalk` — chapter 7's closed loop: kicks, the one batched rollout,
  episodes, the cliff walk's two clones and the recovery comparison;
- :mod:`lecture5.dagger` — DAgger on that loop (``l5.dagger.dagger``) and chapter 9's
  measurement of every learner against the horizon;
- :mod:`lecture5.cloning` — behavior cloning by least squares;
- :mod:`lecture5.compounding` — the compounding-error model of chapter 8 and its figure data;
- :mod:`lecture5.text` — text formatting of numbers, Q tables and trajectories.

Drawing lives in :mod:`lecture5.plotting` and widget wiring in :mod:`lecture5.widgets`,
one module per idea with the same names; self-check feedback in :mod:`lecture5.checks`, the
hand-in and the login in :mod:`lecture5.student` (``l5.student()`` is the login that sets a student's
personal numbers, :mod:`lecture5.personal`; ``l5.login()`` sets it) and TA grading in :mod:`lecture5.grading`. ``import lecture5 as l5`` is all a notebook
needs: every submodule is imported on first use (``l5.widgets.evaluation``, ``l5.lane``).
See docs/architecture.md for the layers and what may import what.
"""

import importlib

from .cloning import fit_bc, lane_features, predict
from .compounding import bc_bound, expected_cliff_cost, naive_cost, simulate_cliff_cost
from .evaluation import (bellman_backup, evaluate_exact, evaluation_sweeps, policy_evaluation,
                         policy_reward, policy_transition, q_values)
from .student import handin, login  # l5.handin(), l5.login(); they import only the standard library
from .lane import Demos, LanePolicy, expert_action, expert_demos, lane_step
from .mdp import (HALLWAY_ACTIONS, LEFT, RIGHT, STAY, TabularMDP, check_policy, hallway,
                  lean_toward_dock, stay_put, toward_dock)
from .returns import Trajectory, discount_weights, discounted_return, return_bound, rollout

__version__ = "0.1.0"

__all__ = [
    "TabularMDP", "hallway", "toward_dock", "stay_put", "lean_toward_dock", "check_policy",
    "LEFT", "STAY", "RIGHT", "HALLWAY_ACTIONS",
    "discounted_return", "discount_weights", "return_bound", "Trajectory", "rollout",
    "bellman_backup", "policy_evaluation", "evaluation_sweeps", "evaluate_exact", "q_values",
    "policy_reward", "policy_transition",
    "fit_bc", "predict", "lane_features", "expert_action", "lane_step", "Demos", "expert_demos", "LanePolicy",
    "expected_cliff_cost", "simulate_cliff_cost", "naive_cost", "bc_bound",
    "handin", "login", "student",
]

#: Submodules that ``lecture5.<name>`` imports on first use (PEP 562).
_SUBMODULES = frozenset({
    "mdp", "returns", "evaluation", "lane", "cliffwalk", "dagger", "shift", "cloning", "compounding", "text",
    "plotting", "widgets", "checks", "student", "grading", "course", "notebook", "personal",
})


def __getattr__(name):
    """Import the submodule ``lecture5.<name>`` when it is first used as an attribute."""
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | _SUBMODULES)

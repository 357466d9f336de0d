"""lecture5: the helper library of the Lecture 5 course (MDP basics and imitation learning, part 1).

The maths lives in small modules that import neither matplotlib nor ipywidgets:

- :mod:`lecture5.mdp` — ``TabularMDP``, the hallway, simple policies;
- :mod:`lecture5.returns` — discounted return and rollouts;
- :mod:`lecture5.evaluation` — Bellman backups and policy evaluation;
- :mod:`lecture5.bc` — behavior cloning by least squares, the lane-keeping expert;
- :mod:`lecture5.cliff` — the compounding-error ("cliff walking") model.

Chapter-specific computations for the simulations, also free of drawing code:
:mod:`lecture5.trips` (ch. 0), :mod:`lecture5.trajectories` (ch. 2),
:mod:`lecture5.value_sims` (ch. 3–5), :mod:`lecture5.cliffwalk` (ch. 7, the
clone's closed loop) and :mod:`lecture5.cliff_sims` (ch. 8).

Drawing lives in :mod:`lecture5.plotting`, widget wiring in :mod:`lecture5.widgets`,
self-check feedback in :mod:`lecture5.checks`, and TA grading in :mod:`lecture5.grading`.
"""

from .bc import Demos, expert_action, expert_demos, fit_bc, lane_features, lane_step, predict
from .cliff import bc_bound, expected_cliff_cost, naive_cost, simulate_cliff_cost
from .evaluation import (bellman_backup, evaluate_exact, evaluation_sweeps, policy_evaluation,
                         policy_reward, policy_transition, q_values)
from .mdp import (HALLWAY_ACTIONS, LEFT, RIGHT, STAY, TabularMDP, check_policy, hallway, stay_put,
                  toward_dock)
from .returns import Trajectory, discount_weights, discounted_return, return_bound, rollout

__version__ = "0.1.0"

__all__ = [
    "TabularMDP", "hallway", "toward_dock", "stay_put", "check_policy",
    "LEFT", "STAY", "RIGHT", "HALLWAY_ACTIONS",
    "discounted_return", "discount_weights", "return_bound", "Trajectory", "rollout",
    "bellman_backup", "policy_evaluation", "evaluation_sweeps", "evaluate_exact", "q_values",
    "policy_reward", "policy_transition",
    "fit_bc", "predict", "lane_features", "expert_action", "lane_step", "Demos", "expert_demos",
    "expected_cliff_cost", "simulate_cliff_cost", "naive_cost", "bc_bound",
]

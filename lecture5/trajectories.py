"""Moved to lecture5.mdp (right_left_policy is lean_toward_dock), .returns, .text; kept while the checks move."""

from .mdp import lean_toward_dock as right_left_policy  # noqa: F401
from .returns import reach_probability, sample_rollouts  # noqa: F401
from .text import format_trajectory  # noqa: F401

__all__ = ['right_left_policy', 'reach_probability', 'sample_rollouts', 'format_trajectory']

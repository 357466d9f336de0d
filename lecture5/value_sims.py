"""Moved to lecture5.mdp, lecture5.returns, lecture5.evaluation and lecture5.text; kept while the checks move."""

from .mdp import lean_toward_dock  # noqa: F401
from .returns import partial_sums  # noqa: F401
from .evaluation import BackupStepper, mc_returns, return_variance, running_estimate  # noqa: F401
from .text import format_q_table  # noqa: F401

__all__ = [
    'lean_toward_dock', 'partial_sums', 'BackupStepper', 'mc_returns', 'return_variance',
    'running_estimate', 'format_q_table']

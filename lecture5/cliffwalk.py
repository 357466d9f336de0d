"""Moved to lecture5.lane; kept while the checks move."""

from .lane import (  # noqa: F401
    CLIFF_OFFSET, HORIZON, KICK_SIZE, CliffWalkWorld, Episode, RecoveryComparison, compare_recovery,
    demonstrated_band, fraction_outside, kick_schedule, make_world, rollout_offsets, run_episode,
    steps_in_band)

__all__ = [
    'CLIFF_OFFSET', 'HORIZON', 'KICK_SIZE', 'CliffWalkWorld', 'Episode', 'RecoveryComparison',
    'compare_recovery', 'demonstrated_band', 'fraction_outside', 'kick_schedule', 'make_world',
    'rollout_offsets', 'run_episode', 'steps_in_band']

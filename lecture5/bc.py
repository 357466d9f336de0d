"""Moved to lecture5.cloning and lecture5.lane; kept while the checks move."""

from .cloning import LANE_FEATURES, fit_bc, lane_features, predict  # noqa: F401
from .lane import (  # noqa: F401
    CROSSWIND, DT, EXPERT_GAINS, K_HEADING, K_OFFSET, LANE_HALF_WIDTH, SHOULDER_PUSH, SPEED, Demos,
    expert_action, expert_demos, lane_step, off_lane_states, road_yaw)

__all__ = [
    'LANE_FEATURES', 'fit_bc', 'lane_features', 'predict', 'CROSSWIND', 'DT', 'EXPERT_GAINS',
    'K_HEADING', 'K_OFFSET', 'LANE_HALF_WIDTH', 'SHOULDER_PUSH', 'SPEED', 'Demos', 'expert_action',
    'expert_demos', 'lane_step', 'off_lane_states', 'road_yaw']

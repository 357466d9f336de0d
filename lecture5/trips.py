"""Moved to lecture5.returns and lecture5.text; kept while the checks move."""

from .returns import (  # noqa: F401
    TripComparison, compare_trip, discounted_rewards, go_return, go_return_curve, stay_return,
    trip_rewards)
from .text import signed  # noqa: F401

__all__ = [
    'TripComparison', 'compare_trip', 'discounted_rewards', 'go_return', 'go_return_curve',
    'stay_return', 'trip_rewards', 'signed']

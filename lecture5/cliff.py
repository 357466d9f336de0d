"""Moved to lecture5.compounding; kept while the checks move."""

from .compounding import bc_bound, expected_cliff_cost, naive_cost, simulate_cliff_cost  # noqa: F401

__all__ = ['bc_bound', 'expected_cliff_cost', 'naive_cost', 'simulate_cliff_cost']

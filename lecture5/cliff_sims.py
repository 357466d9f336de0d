"""Moved to lecture5.compounding; kept while the checks move."""

from .compounding import (  # noqa: F401
    MEASURED_HORIZONS, CliffCurves, cliff_cost_std, cliff_curves, cost_ratio, crossover_horizon,
    measure_cliff_costs)

__all__ = [
    'MEASURED_HORIZONS', 'CliffCurves', 'cliff_cost_std', 'cliff_curves', 'cost_ratio',
    'crossover_horizon', 'measure_cliff_costs']

"""Drawing: functions that take a matplotlib ``ax`` plus data and return the artists they made.

One module per idea, named like the domain module whose arrays it draws:
:mod:`~lecture5.plotting.mdp` (the MDP loop), :mod:`~lecture5.plotting.returns` (the hallway
trip, trajectories, partial sums), :mod:`~lecture5.plotting.evaluation` (values, Q grid,
Monte Carlo convergence, backup bars), :mod:`~lecture5.plotting.cliffwalk` (the cliff walk),
:mod:`~lecture5.plotting.cloning` (demonstrations and the clone),
:mod:`~lecture5.plotting.compounding` (cost against horizon), :mod:`~lecture5.plotting.dagger`
(chapter 9: DAgger's clone and every learner's cost against H) and
:mod:`~lecture5.plotting.ladder` (the cheat sheet). :mod:`lecture5.plotting.style` holds the
shared, colour-blind-safe palette (Okabe & Ito 2008). Each submodule is imported on first
use, so ``l5.plotting.returns.draw_partial_sums`` works after ``import lecture5 as l5``.
"""

import importlib

_SUBMODULES = frozenset({"mdp", "returns", "evaluation", "cliffwalk", "cloning", "compounding", "dagger", "ladder",
                         "style"})


def __getattr__(name):
    """Import the submodule ``lecture5.plotting.<name>`` when it is first used as an attribute."""
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

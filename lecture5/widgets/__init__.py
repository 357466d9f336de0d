"""Widget wiring: builder functions that *return* an ipywidgets widget.

A test can build one, set ``slider.value`` or call ``button.click()``, and read
the figure's artists, all without a browser. One module per idea, named like the
domain and plotting modules it wires: :mod:`~lecture5.widgets.mdp`,
:mod:`~lecture5.widgets.returns`, :mod:`~lecture5.widgets.evaluation`,
:mod:`~lecture5.widgets.cliffwalk`, :mod:`~lecture5.widgets.compounding` and
:mod:`~lecture5.widgets.dagger`. Each is
imported on first use (``l5.widgets.evaluation.backup_stepper_widget``).

Every builder follows one protocol, :class:`Simulation` (in ``_common.py``): it
makes the figure's image, the error output and the blitted refresh, names the
controls (``box.gamma_slider``, ``box.run_button``), guards the callbacks and
assembles the box.
"""

import importlib

from ._common import Simulation, figure_image, grading_mode, show

__all__ = ["Simulation", "figure_image", "grading_mode", "show"]

_SUBMODULES = frozenset({"mdp", "returns", "evaluation", "cliffwalk", "compounding", "dagger"})


def __getattr__(name):
    """Import the submodule ``lecture5.widgets.<name>`` when it is first used as an attribute."""
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

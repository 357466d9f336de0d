"""Helpers shared by every widget builder."""

from __future__ import annotations

import os

__all__ = ["grading_mode", "show", "figure_image"]


def grading_mode() -> bool:
    """True while nbgrader autogrades (it sets ``NBGRADER_EXECUTION``): widgets then do nothing."""
    return bool(os.environ.get("NBGRADER_EXECUTION"))


def show(builder, *args, **kwargs):
    """Build a widget with ``builder(*args, **kwargs)`` and display it, unless autograding.

    Returns ``None`` (so that, as the last line of a cell, the widget is not
    shown twice). Under nbgrader the heavy work is skipped entirely, so no
    graded value can ever depend on a widget. Tests call the builders directly.
    """
    if grading_mode():
        print("(interactive simulation skipped while autograding)")
        return None
    from IPython.display import display

    display(builder(*args, **kwargs))
    return None


def figure_image(fig, dpi: int = 90):
    """An ``ipywidgets.Image`` that shows ``fig`` as a PNG, with a ``refresh()`` to redraw it.

    Builders update the figure's artists in place (``set_data``, ``set_height``,
    ``set_text`` ...) and then call ``image.refresh()``: the figure is never
    rebuilt, only re-rendered by Agg into the same widget. The figure is kept
    as ``image.figure`` so that tests can read its artists.
    """
    import ipywidgets as widgets
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from ._blit import encode_png

    image = widgets.Image(format="png", layout=widgets.Layout(max_width="100%", height="auto"))
    fig.set_dpi(dpi)
    canvas = FigureCanvasAgg(fig)

    def refresh():
        canvas.draw()
        image.value = encode_png(np.asarray(canvas.buffer_rgba())[..., :3])

    image.figure = fig
    image.refresh = refresh
    refresh()
    return image

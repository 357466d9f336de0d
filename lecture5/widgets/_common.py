"""Helpers shared by every widget builder, and :class:`Simulation`, the protocol they all follow."""

from __future__ import annotations

import functools

from ..plotting.style import grading_mode   # nbgrader, or the hand-in's run: widgets then do nothing

__all__ = ["grading_mode", "show", "figure_image", "Simulation"]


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


def figure_image(fig, dpi: int = 90, moving=None, occasional=()):
    """An ``ipywidgets.Image`` that shows ``fig`` as a PNG, with a ``refresh()`` to redraw it.

    Builders update the figure's artists in place (``set_data``, ``set_height``,
    ``set_text`` ...) and then call ``image.refresh()``: the figure is never
    rebuilt, only re-rendered by Agg into the same widget. The layout engine
    runs once, at the first render, and is then switched off (the axes stay put).

    With ``moving`` (the artists the callbacks change) the refresh is blitted
    (:func:`._blit.blit_refresh`): the rest is rendered once and cached, with the
    ``occasional`` artists (changed by only some callbacks) drawn into that cache
    by ``image.refresh.rebase()``. Without ``moving`` every refresh renders the
    whole figure (:func:`._blit.agg_refresh`).
    Either way ``image.refresh_all()`` re-renders the cached background too
    (after a change to a still artist) and ``image.full_refresh()`` renders
    everything from scratch. The figure is kept as ``image.figure``.
    """
    import ipywidgets as widgets

    from ._blit import agg_refresh, blit_refresh

    image = widgets.Image(format="png", layout=widgets.Layout(max_width="100%", height="auto"))
    image.figure = fig
    if moving is None:
        refresh = agg_refresh(fig, image, dpi=dpi, freeze_layout=True)
    else:
        refresh = blit_refresh(fig, image, moving, dpi=dpi, freeze_layout=True, occasional=occasional)
    image.refresh, image.refresh_all, image.full_refresh = refresh, refresh.refresh_all, refresh.full_refresh
    return image


class Simulation:
    """The protocol of every simulation widget: one figure, one image, one error output, named controls.

    A builder draws its figure (``draw_…`` from :mod:`lecture5.plotting`), makes
    ``sim = Simulation(fig, artists, moving=...)`` (``moving``: the artists the
    callbacks change, blitted over a cached background; ``occasional``: those
    only some callbacks change, redrawn into that background by
    ``sim.refresh(rebase=True)``; neither: every refresh renders the whole
    figure), names each control with
    :meth:`control`, wires its callbacks with :meth:`on` (they take no
    arguments, update the artists in place and end with :meth:`refresh`) and
    returns :meth:`box`. Every callback is guarded: an exception inside it is
    written to ``box.output`` (and cleared by the next callback that succeeds),
    never lost in the kernel's log.

    >>> import ipywidgets as widgets
    >>> from lecture5.plotting.style import new_figure
    >>> fig, ax = new_figure()
    >>> line, = ax.plot([0, 1], [0, 1])
    >>> sim = Simulation(fig, {"line": line}, moving=[line])
    >>> slider = sim.control(slope_slider=widgets.FloatSlider(value=1.0, description="slope"))
    >>> def redraw():
    ...     line.set_ydata([0, slider.value])
    ...     sim.refresh()
    >>> sim.on(redraw, slider)
    >>> box = sim.box([slider])
    >>> box.slope_slider.value = 0.5
    >>> float(box.artists["line"].get_ydata()[1]), box.output.outputs
    (0.5, ())
    >>> def broken():
    ...     raise ValueError("no slope")
    >>> sim.on(broken, slider)
    >>> box.slope_slider.value = 0.2
    >>> box.output.outputs[0]["text"]
    'ValueError: no slope\\n'
    """

    def __init__(self, fig, artists=None, *, moving=None, occasional=(), dpi: int = 90):
        import ipywidgets as widgets

        self.figure, self.artists = fig, artists
        self.image = figure_image(fig, dpi=dpi, moving=moving, occasional=occasional)
        self.output = widgets.Output()
        self.controls: dict = {}

    def control(self, **named):
        """Register each widget under its keyword (``gamma_slider=...``, ``run_button=...``) as ``box.<name>``.

        Returns the widget, or a tuple of the widgets in keyword order when there are several.
        """
        self.controls.update(named)
        widgets = tuple(named.values())
        return widgets[0] if len(widgets) == 1 else widgets

    def guard(self, fn):
        """``fn`` as a widget callback: its arguments are dropped and its errors go to ``self.output``."""
        output = self.output

        @functools.wraps(fn)
        def callback(*_):
            try:
                fn()
            except Exception as exc:  # shown to the student, not swallowed
                output.outputs = ()
                output.append_stdout(f"{type(exc).__name__}: {exc}\n")
            else:
                if output.outputs:
                    output.outputs = ()
        return callback

    def on(self, fn, *controls) -> None:
        """Run ``fn()``, guarded, on every click of a button and every new ``value`` of the other controls."""
        callback = self.guard(fn)
        for widget in controls:
            if hasattr(widget, "on_click"):
                widget.on_click(callback)
            else:
                widget.observe(callback, names="value")

    def refresh(self, rebase: bool = False) -> None:
        """Re-render the figure into the image (blitted when the simulation was made with ``moving``).

        With ``rebase`` the ``occasional`` artists are first redrawn into the cached background.
        """
        if rebase:
            self.image.refresh.rebase()
        self.image.refresh()

    def box(self, above, below=(), **attributes):
        """The simulation's ``VBox``: ``above``, the image, ``below``, the error output.

        The box carries the registered controls, ``image``, ``figure``,
        ``artists``, ``output``, ``refresh`` and ``simulation`` as attributes,
        then every keyword of ``attributes`` (a status line, the current state).
        """
        import ipywidgets as widgets

        box = widgets.VBox([*above, self.image, *below, self.output])
        named = {**self.controls, "image": self.image, "figure": self.figure, "artists": self.artists,
                 "output": self.output, "refresh": self.refresh, "simulation": self, **attributes}
        for name, value in named.items():
            setattr(box, name, value)
        return box

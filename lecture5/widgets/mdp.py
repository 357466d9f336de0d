"""Simulation 2 (chapter 1): the MDP loop as a ring; a button per piece lights it up and explains it."""

from __future__ import annotations

import ipywidgets as widgets

from ..plotting import mdp as loop_plot
from ..plotting.style import caption, new_figure
from ._common import Simulation

__all__ = ["EXPLANATIONS", "mdp_loop_widget"]

#: What each piece of the loop is, with its hallway example (shown when its button is clicked).
EXPLANATIONS = {
    "State": ("<b>State s<sub>t</sub></b>: a snapshot of everything that matters right now. "
              "In the hallway it is the tile number, 0 to 5. Because of the Markov property, "
              "this snapshot is all the robot needs: how it got here adds nothing."),
    "Policy": ("<b>Policy π(a|s)</b>: the robot's decision rule, a distribution over actions for "
               "each state. It is the one piece we get to choose (and later, to learn). Example: "
               "on every tile, step right with probability 1."),
    "Action": ("<b>Action a<sub>t</sub></b>: the lever the policy pulls this step. In the hallway "
               "there are three, in this order everywhere in the course: 0 = left, 1 = stay, 2 = right."),
    "Transition": ("<b>Transition p(s'|s,a)</b>: the world's rules. Given the current state and "
                   "the action, it says where the robot can land and how likely each landing is. "
                   "Its output is the next state, which closes the ring. In the hallway: a step left on "
                   "tile 0 bumps the wall and stays on tile 0; the dock keeps the robot forever."),
    "Reward": ("<b>Reward r(s,a)</b>: one number that scores this step. It branches off the loop: "
               "the robot collects it, but it does not move the robot. In the hallway: −0.1 per "
               "move, +1.0 for the move that arrives at the dock, 0 for staying."),
}


def mdp_loop_widget(selected: str | None = None, dpi: int = 90):
    """Build the MDP-loop simulation: five buttons, the ring, and an explanation panel.

    A click recolours its piece in place and re-renders the whole figure (the
    changes are scattered over the ring, so there is nothing to blit).

    Returns an ``ipywidgets.VBox`` (a :class:`~lecture5.widgets.Simulation`'s box)
    with ``buttons`` (a dict name → ``Button``), ``explanation`` (an ``HTML``),
    ``image``, ``figure``, ``artists``, ``output`` and ``selected`` (the name of
    the highlighted piece, or ``None``).
    """
    fig, ax = new_figure(6.5, 4.4)
    artists = loop_plot.draw_mdp_loop(ax)
    caption(fig, "Follow the ring: the transition's output is the next state; the reward only keeps score.")
    sim = Simulation(fig, artists, dpi=dpi)
    explanation = widgets.HTML("Click a piece above.")
    buttons = {name: widgets.Button(description=name, tooltip=f"highlight the {name.lower()} in the loop")
               for name in loop_plot.LOOP_PIECES}

    def select(name):
        loop_plot.highlight_piece(artists, name)
        for piece, button in buttons.items():
            button.button_style = "warning" if piece == name else ""
        explanation.value = EXPLANATIONS[name] if name else "Click a piece above."
        box.selected = name
        sim.refresh()

    for name, button in buttons.items():
        sim.on(lambda name=name: select(name), button)
    box = sim.box([widgets.HBox(list(buttons.values()))], [explanation], buttons=buttons,
                  explanation=explanation, selected=None, select=select)
    if selected is not None:
        select(selected)
    return box

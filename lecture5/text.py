"""Text formatting of the course's numbers, tables and trajectories (plain strings, no drawing)."""

from __future__ import annotations

import numpy as np

__all__ = ["signed", "format_q_table", "format_trajectory"]


def signed(x: float, decimals: int = 3) -> str:
    """``x`` with a sign and ``decimals`` decimals, never showing "-0.000".

    Examples
    --------
    >>> signed(-0.00004), signed(0.3125)
    ('+0.000', '+0.312')
    """
    return f"{round(float(x), decimals) + 0.0:+.{decimals}f}"


def format_q_table(mdp, Q, decimals: int = 3) -> str:
    """Q(s, a) as a small text table: one row per non-terminal state, one column per action.

    Examples
    --------
    >>> from lecture5.mdp import hallway
    >>> print(format_q_table(hallway(n_tiles=3), [[0.62, 0.72, 0.8], [0.62, 0.9, 1.0], [0, 0, 0]]))
    state     left   stay  right
    A        0.620  0.720  0.800
    B        0.620  0.900  1.000
    """
    Q = np.asarray(Q, dtype=float)
    if Q.shape != (mdp.n_states, mdp.n_actions):
        raise ValueError(f"Q must have shape (S, A) = {(mdp.n_states, mdp.n_actions)}; got {Q.shape}")
    width = max(6, decimals + 4)
    name_w = max(5, max(len(n) for n in mdp.state_names))
    lines = ["state".ljust(name_w) + "".join(a.rjust(width + 1) for a in mdp.action_names)]
    for s in np.flatnonzero(~mdp.terminal):
        cells = "".join(f"{q:{width + 1}.{decimals}f}" for q in Q[s])
        lines.append(mdp.state_names[s].ljust(name_w) + cells)
    return "\n".join(lines)


def format_trajectory(trajectory, mdp) -> str:
    """τ = (s_0, a_0, s_1, a_1, ..., s_T) written out with the MDP's state and action names.

    Examples
    --------
    >>> from lecture5.mdp import hallway, toward_dock
    >>> from lecture5.returns import rollout
    >>> mdp = hallway(n_tiles=3)
    >>> format_trajectory(rollout(mdp, toward_dock(mdp), 0, 5), mdp)
    'τ = (A, right, B, right, DOCK)'
    """
    parts = []
    for s, a in zip(trajectory.states[:-1], trajectory.actions):
        parts += [mdp.state_names[s], mdp.action_names[a]]
    parts.append(mdp.state_names[trajectory.states[-1]])
    return "τ = (" + ", ".join(parts) + ")"

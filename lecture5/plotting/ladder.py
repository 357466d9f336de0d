"""Chapter 10's static figure: the lecture as a ladder of ideas, from the MDP to the εH² cliff.

The notation is the course's: the tuple (S, A, P, R, γ) (the lecture writes (S, A, p, r),
chapter 1 says so once), and the cliff's cost εH²/2 while εH ≪ 1, under the bound εH².

``draw_ladder(ax)`` draws the rungs top to bottom, each a box with a title and
one line of detail, joined by arrows labelled with the question that leads to
the next rung. The last rung (the fix: chapter 9 previews it, Lecture 6 develops it) is drawn dashed.
"""

from __future__ import annotations

from .style import COLORS

__all__ = ["LADDER", "draw_ladder"]

#: (title, one line of detail, the question that leads to the next rung, colour key).
LADDER = (
    ("MDP (S, A, P, R, γ)", "states, actions, transitions, rewards, discount; the Markov property",
     "what should the robot want?", "blue"),
    ("Return and value", "G = Σ γᵗ rₜ;  V^π(s) = expected G from s under π",
     "how do we compute V^π?", "blue"),
    ("Bellman backups", "V(s) = r(s, π(s)) + γ V(s′), swept to a fixed point",
     "shortcut: skip the reward, copy an expert", "blue"),
    ("Behavior cloning", "supervised fit of π to the expert's (state, action) pairs",
     "but the clone picks its own test states...", "orange"),
    ("Distribution shift", "the i.i.d. assumption breaks: one slip, then unfamiliar states",
     "how much does that cost?", "orange"),
    ("The cliff: cost ≈ εH²/2  (≤ εH²)", "quadratic while εH ≪ 1, capped by H beyond",
     "the fix (chapter 9, then Lecture 6)", "vermillion"),
    ("DAgger", "put the expert back in the loop: label the states the clone visits",
     None, "green"),
)


def draw_ladder(ax, rungs=LADDER, highlight: int | None = None) -> dict:
    """Draw the ladder on ``ax`` (axes turned off); return ``{"boxes": [...], "arrows": [...]}``.

    Parameters
    ----------
    ax : matplotlib Axes
    rungs : sequence of (title, detail, question-to-next, colour key in ``COLORS``)
    highlight : index of a rung to draw with a thicker edge, or None
    """
    n = len(rungs)
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.5, n - 0.5)
    ax.invert_yaxis()
    ax.axis("off")
    boxes, arrows = [], []
    for i, (title, detail, _, colour) in enumerate(rungs):
        last = i == n - 1
        box = ax.text(0.5, i, f"{title}\n{detail}", ha="center", va="center", fontsize=9,
                      linespacing=1.5,
                      bbox=dict(boxstyle="round,pad=0.45", fc="white", ec=COLORS[colour],
                                lw=2.6 if i == highlight else 1.6, ls="--" if last else "-"))
        boxes.append(box)
    for i, (_, _, question, _) in enumerate(rungs[:-1]):
        arrow = ax.annotate("", xy=(0.5, i + 0.72), xytext=(0.5, i + 0.28),
                            arrowprops=dict(arrowstyle="-|>", color=COLORS["grey"], lw=1.3))
        ax.text(0.53, i + 0.5, question, ha="left", va="center", fontsize=8, style="italic",
                color=COLORS["black"])
        arrows.append(arrow)
    return {"boxes": boxes, "arrows": arrows}

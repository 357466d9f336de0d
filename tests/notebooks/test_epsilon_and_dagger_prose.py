"""What chapters 7, 9 and 10 must say right: the two meanings of ε, and DAgger's guarantee as stated.

Read from the masters (no execution); the numbers themselves are computed in code cells by the library.
"""

from __future__ import annotations

import numpy as np

import lecture5 as l5
from lecture5 import course, notebook


def _cells(stem):
    return notebook.cells(notebook.load(course.SOURCE / f"{stem}.ipynb"))


def _markdown(stem):
    return "\n".join(c.source for c in _cells(stem) if c.role == "markdown")


def _code(stem):
    return "\n".join(c.source for c in _cells(stem) if c.role == "code")


def test_chapters_7_and_9_say_what_epsilon_is_in_each_model():
    for stem in ("07_not_iid", "09_dagger_preview"):
        text = _markdown(stem)
        assert "kick rate" in text and r"d_{\pi^*}" in text, stem
    assert "l5.shift.mistake_rate(" in _code("09_dagger_preview")


def test_chapter_9_measures_the_linear_expert_and_types_none_of_its_numbers():
    assert "l5.shift.swap_in_linear_expert(" in _code("09_dagger_preview")
    text = _markdown("09_dagger_preview")
    world = l5.cliffwalk.make_world(0)
    rate = l5.shift.mistake_rate(l5.LanePolicy.linear(world.w_clone), 0.05)
    for written in (f"{rate:.3f}", f"{rate:.2f}", f"{100 * rate:.1f}"):
        assert written not in text, f"the mistake rate {written} is typed in the prose; print it from the library"
    assert np.isclose(l5.shift.swap_in_linear_expert(0.05, n_episodes=100).remaining(), 0.0, atol=0.01)


def test_the_dagger_guarantee_is_stated_with_its_conditions_where_it_is_taught():
    ch09, ch10 = _markdown("09_dagger_preview"), _markdown("10_cheat_sheet")
    for text in (ch09, ch10):
        assert r"u\,T\,\varepsilon_N" in text
    for needed in ("no-regret", "recoverability", "best policy in the class", "not necessarily the last",
                   "Here that is round 1"):
        assert needed in ch09, needed
    for stem in course.masters():
        assert "training distribution is the clone's" not in _markdown(stem.stem), stem.stem

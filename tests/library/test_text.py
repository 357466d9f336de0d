"""Text formatting of the course's tables and numbers (lecture5.text)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lecture5 as l5


def test_format_q_table_lists_live_states_and_actions():
    mdp = l5.hallway(6)
    V = l5.evaluate_exact(mdp, l5.toward_dock(mdp), 0.9)
    lines = l5.text.format_q_table(mdp, l5.q_values(mdp, V, 0.9)).splitlines()
    assert lines[0].split() == ["state", "left", "stay", "right"]
    assert len(lines) == 1 + 5 and not any("DOCK" in line for line in lines)
    assert lines[-1].split()[-1] == "1.000"
    with pytest.raises(ValueError):
        l5.text.format_q_table(mdp, np.zeros((2, 3)))

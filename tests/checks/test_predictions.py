"""Predictions are graded for commitment: any option earns the point, a blank or a non-answer none.

The self-check says so, then says whether the measurement below will agree and why; the
hidden test accepts every option and nothing else; the prediction's heading tells the student.
"""

from __future__ import annotations

import pytest

from lecture5 import course, notebook
from lecture5.checks import CheckFailed, ch00, ch05, ch07, ch08

PREDICTIONS = {"00_hallway": (ch00, "q-predict-closer", "test-q-predict-closer", "Prediction 0"),
               "05_bellman": (ch05, "q-sweeps", "test-q-sweeps", "Prediction 5"),
               "07_not_iid": (ch07, "q-predict-outside", "test-predict-outside", "Prediction 7"),
               "08_cliff_cost": (ch08, "q-growth", "test-q-growth", "Prediction 8")}


@pytest.mark.parametrize("stem", sorted(PREDICTIONS))
def test_every_option_passes_and_says_whether_the_measurement_agrees(stem, capsys):
    module = PREDICTIONS[stem][0]
    verdicts = []
    for letter in "abcd":
        module.check_prediction(letter.upper())
        out = capsys.readouterr().out
        assert out.startswith("✔ ") and "earns the point" in out, out
        verdicts.append("will agree" in out)
    assert verdicts.count(True) == 1, "exactly one option matches the measurement"


@pytest.mark.parametrize("stem", sorted(PREDICTIONS))
@pytest.mark.parametrize("bad", ["e", "b or c", "", 2, "ab"])
def test_a_non_answer_does_not_pass(stem, bad):
    with pytest.raises(CheckFailed, match="one letter"):
        PREDICTIONS[stem][0].check_prediction(bad)


@pytest.mark.parametrize("stem", sorted(PREDICTIONS))
def test_a_blank_is_not_answered(stem):
    with pytest.raises(NotImplementedError):
        PREDICTIONS[stem][0].check_prediction(None)


@pytest.mark.parametrize("stem", sorted(PREDICTIONS))
def test_the_hidden_test_accepts_every_option_and_nothing_else(stem):
    _, answer_id, test_id, label = PREDICTIONS[stem]
    master = notebook.load(course.SOURCE / f"{stem}.ipynb")
    hidden = "\n".join(notebook.find(master, test_id).lines(notebook.HIDDEN))
    name = notebook.find(master, answer_id).source.split("=", 1)[0].strip()
    for value, ok in (("a", True), ("d", True), (" C ", True), ("e", False), ("", False), (None, False), (2, False)):
        ns = {name: value}
        try:
            exec(hidden, ns)  # noqa: S102 - the master's own hidden test
            passed = True
        except AssertionError:
            passed = False
        assert passed == ok, (stem, value)
    heading = [c.source for c in notebook.cells(master) if c.cell_type == "markdown" and f"**{label} (" in c.source]
    assert heading and "any option earns the point" in heading[0]

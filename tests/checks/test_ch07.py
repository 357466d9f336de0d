"""Self-checks of chapter 7 (not i.i.d.), ``lecture5.checks.ch07``: right answers pass, each typical mistake gets its hint,
and no message ever contains the expected answer."""


import re
import numpy as np
import pytest

import lecture5 as l5
from lecture5.checks import ch07
from tests import course_grading as CG
from tests.checks.hints import fails_with
from tests.checks.inprocess import hidden_scores as _hidden_scores


@pytest.fixture(scope="module")
def reference():
    """The clone's mean fraction of steps outside the band at ε = 0.1, over seeds 0..49 (exercise 7.1)."""
    world = l5.cliffwalk.make_world(0)
    fracs = [l5.cliffwalk.run_episode(world, 0.1, seed=s).fraction_outside for s in range(50)]
    return {"mean_fraction": float(np.mean(fracs))}


def test_unanswered_raise_not_implemented():
    def stub(*args):
        raise NotImplementedError()
    for check, value in ((ch07.check_prediction, None), (ch07.check_mean_fraction, None),
                         (ch07.check_quiz, None)):
        with pytest.raises(NotImplementedError):
            check(value)


# --- chapter 7 --------------------------------------------------------------------------------

def test_chapter7_right_answers_pass(reference, capsys):
    ch07.check_prediction("c")
    ch07.check_mean_fraction(reference["mean_fraction"])
    ch07.check_quiz("d")
    assert capsys.readouterr().out.count("passed") == 3


@pytest.mark.parametrize("letter", ["a", "b", "d"])
def test_prediction_wrong_letters_explain_without_naming_the_answer(letter, capsys):
    ch07.check_prediction(letter)   # graded for commitment: it passes
    msg = capsys.readouterr().out
    assert ch07._PREDICTION_FEEDBACK[letter] in msg and "disagree" in msg
    assert "0.7" not in msg and "(c)" not in msg.lower()


def _teammate(world, epsilon, seed):
    kicks = l5.cliffwalk.kick_schedule(epsilon, rng=np.random.default_rng(seed))
    ey, eth = l5.cliffwalk.rollout_offsets(l5.LanePolicy.expert(), kicks)
    out = []
    for t in range(len(kicks)):
        (y, th), = l5.lane.lane_step([[ey[t], eth[t]]], world.w_clone @ [ey[t], eth[t], 1.0] + kicks[t])
        out.append(y)
    return l5.cliffwalk.fraction_outside(out, world.band)


def test_mean_fraction_mistakes_get_their_hint(reference):
    world = l5.cliffwalk.make_world(0)
    rec = np.mean([l5.cliffwalk.fraction_outside(
        l5.cliffwalk.run_episode(world, 0.1, seed=s, policy="recovery").offsets[1:], world.band) for s in range(50)])
    with_s0 = np.mean([l5.cliffwalk.fraction_outside(l5.cliffwalk.run_episode(world, 0.1, seed=s).offsets, world.band)
                       for s in range(50)])
    one = l5.cliffwalk.run_episode(world, 0.1, seed=0).fraction_outside
    secret = [reference["mean_fraction"]]
    teammate = np.mean([_teammate(world, 0.1, s) for s in range(50)])
    fails_with(ch07.check_mean_fraction, teammate, hint="teammate's number", secrets=secret)
    fails_with(ch07.check_mean_fraction, rec, hint="recoveries", secrets=secret)
    fails_with(ch07.check_mean_fraction, with_s0, hint="s_0", secrets=secret)
    fails_with(ch07.check_mean_fraction, one, hint="single episode", secrets=secret)
    fails_with(ch07.check_mean_fraction, 100 * reference["mean_fraction"], hint="percentage", secrets=secret)
    fails_with(ch07.check_mean_fraction, 0.5, hint="Fix teammate_fraction", secrets=secret)


@pytest.mark.parametrize("letter", ["a", "b", "c"])
def test_quiz7_wrong_letters_hint_without_naming_the_answer(letter):
    msg = fails_with(ch07.check_quiz, letter, hint=re.escape(ch07._QUIZ_FEEDBACK[letter]))
    assert "(d)" not in msg.lower()


def test_quiz_hashes_are_the_right_letters():
    from lecture5.checks import answer_hash
    assert ch07._QUIZ == answer_hash("d", salt="Chapter 7 question")
    assert ch07._PREDICTION == answer_hash("c", salt="Prediction 7")


# --- the hidden tests themselves, run in-process (fast; nbgrader proves the same in test_grading_properties) ---


@pytest.mark.parametrize("stem", ["07_not_iid"])
def test_hidden_tests_pass_the_master_and_fail_every_wrong_answer(stem, monkeypatch):
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    full, checked_by = _hidden_scores(stem)
    assert all(full.values()), full
    for label, replacements in CG.wrong_answers(stem).items():
        scores, _ = _hidden_scores(stem, replacements)
        assert sum(scores.values()) < sum(full.values()), f"{label} earns full marks"
        for grade_id in replacements:
            test_id = checked_by[grade_id]
            assert scores[test_id] == 0, f"{label}: the hidden tests of {test_id} pass a wrong answer"

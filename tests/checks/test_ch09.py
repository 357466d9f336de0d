"""Chapter 9's self-checks: honest answers pass, every wrong answer gets its own hint, no hint reveals a value."""

from __future__ import annotations


import numpy as np
import pytest

from tests import course_grading as CG
from tests.checks.hints import assert_hint_hides
import lecture5 as l5
from lecture5 import course, notebook
from lecture5.checks import CheckFailed, ch09

STEM = "09_dagger_preview"
WRONG = CG.wrong_answers(STEM)


def _master_source(grade_id):
    cell = notebook.find(notebook.load(course.SOURCE / f"{STEM}.ipynb"), grade_id)
    if grade_id == "ex-dagger-lab":
        return "\n".join(notebook.region_lines(cell.source, notebook.SOLUTION))
    return "\n".join(line for line in cell.source.splitlines() if not line.strip().startswith("### "))


def _namespace(round_source=None):
    ns = {"np": np, "l5": l5}
    exec(round_source or _master_source("ex-dagger-round"), ns)  # noqa: S102
    return ns


def _lab(ns, lab_source):
    exec("world = l5.cliffwalk.make_world(0)\nepsilon, n_rounds, n_episodes, seed = 0.05, 4, 20, 10\n" + lab_source,
         ns)  # noqa: S102
    return ns["lab_weights"], ns["lab_sizes"]


#: Answers that differ from the master's in style only: loops, time-major order, own least squares, `sum`.
HONEST_ROUNDS = {
    "loops-and-normal-equations": '''
def dagger_round(w, states, actions, kicks, expert):
    y, th = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)
    rows = []
    for t in range(kicks.shape[1]):           # step by step: the new pairs come in another order
        for e in range(kicks.shape[0]):
            if abs(y[e, t]) <= l5.lane.CLIFF_OFFSET:
                rows.append([y[e, t], th[e, t]])
    visited = np.array(rows).reshape(-1, 2)
    S = np.vstack([states, visited])
    A = np.concatenate([actions, expert(visited)])
    X = np.column_stack([S, np.ones(len(S))])
    sum = np.linalg.solve(X.T @ X, X.T @ A)
    return sum, S, A
''',
    "lists-and-lstsq": '''
def dagger_round(w, states, actions, kicks, expert):
    offsets, headings = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)
    new_states = []
    for ep_y, ep_th in zip(offsets, headings):
        for y, th in zip(ep_y[:-1], ep_th[:-1]):
            if abs(y) > l5.lane.CLIFF_OFFSET:
                break
            new_states.append((y, th))
    new_states = np.array(new_states)
    all_states = np.concatenate([np.asarray(states).reshape(-1, 2), new_states])
    all_actions = np.concatenate([actions, l5.predict(l5.lane_features(new_states), np.zeros(3)) + expert(new_states)])
    w_new, *_ = np.linalg.lstsq(l5.lane_features(all_states), all_actions, rcond=None)
    return (w_new, all_states, all_actions)
''',
}

#: The hint each wrong answer of Exercise 9.1 must get (a phrase of it).
ROUND_HINTS = {
    "replace-instead-of-aggregate": "aggregates",
    "label-with-the-clones-own-action": "clone's own actions",
    "roll-out-the-expert-not-the-clone": "states the expert visits",
    "always-label-with-l5-expert-action": "the `expert` you are given",
    "forgets-to-refit": "is the old w",
    "refits-on-the-new-pairs-only": "new pairs only",
    "labels-the-final-state-too": "last state s_H",
    "labels-the-car-in-the-ditch": "left the road",
    "calls-the-library": "calls lecture5's own code",
}
LAB_HINTS = {
    "rolls-out-the-old-policy-every-round": "newest",
    "a-fresh-generator-every-round": "same kicks",
    "every-round-restarts-from-the-demos": "started again from the demonstrations",
    "lab-without-round-zero": "round 0",
}


def test_blank_answers_are_not_implemented():
    with pytest.raises(NotImplementedError):
        ch09.check_dagger_round(None)
    with pytest.raises(NotImplementedError):
        ch09.check_lab(None, None)


def test_the_master_round_passes(capsys):
    ch09.check_dagger_round(_namespace()["dagger_round"])
    assert "passed" in capsys.readouterr().out


@pytest.mark.parametrize("label", sorted(HONEST_ROUNDS))
def test_honest_variants_pass_the_check_and_the_lab(label, capsys):
    ns = _namespace(HONEST_ROUNDS[label])
    ch09.check_dagger_round(ns["dagger_round"])
    ch09.check_lab(*_lab(ns, _master_source("ex-dagger-lab")))
    out = capsys.readouterr().out
    assert out.count("passed") == 2, out


def test_every_wrong_round_is_covered_here():
    assert sorted(ROUND_HINTS) == sorted(k for k, v in WRONG.items() if "ex-dagger-round" in v)
    assert sorted(LAB_HINTS) == sorted(k for k, v in WRONG.items() if "ex-dagger-lab" in v)


@pytest.mark.parametrize("label", sorted(ROUND_HINTS))
def test_each_wrong_round_gets_its_own_hint_and_no_value(label):
    ns = _namespace(WRONG[label]["ex-dagger-round"])
    with pytest.raises(CheckFailed) as err:
        ch09.check_dagger_round(ns["dagger_round"])
    message = str(err.value)
    assert ROUND_HINTS[label] in message, message
    # nothing the check compares with appears in the hint: no data set size, no weight
    world = l5.cliffwalk.make_world(0)
    for _, args in ch09._cases():
        w, S, A = l5.dagger.dagger_round(*args)
        assert_hint_hides(message, len(A), len(A) - len(args[2]), w)
    assert_hint_hides(message, len(world.demos))


@pytest.mark.parametrize("label", sorted(LAB_HINTS))
def test_each_wrong_lab_gets_its_own_hint(label):
    ns = _namespace()
    weights, sizes = _lab(ns, WRONG[label]["ex-dagger-lab"])
    with pytest.raises(CheckFailed) as err:
        ch09.check_lab(weights, sizes)
    message = str(err.value)
    assert LAB_HINTS[label] in message, message
    run = l5.dagger.dagger(0.05, 4, 20, rng=np.random.default_rng(10))
    assert_hint_hides(message, *run.n_samples[1:])


def test_a_wrong_round_fails_the_lab_too():
    ns = _namespace(WRONG["replace-instead-of-aggregate"]["ex-dagger-round"])
    with pytest.raises(CheckFailed):
        ch09.check_lab(*_lab(ns, _master_source("ex-dagger-lab")))


def test_the_lab_is_the_librarys_dagger_from_the_same_seed():
    ns = _namespace()
    weights, sizes = _lab(ns, _master_source("ex-dagger-lab"))
    run = l5.dagger.dagger(ch09.LAB["epsilon"], ch09.LAB["n_rounds"], ch09.LAB["n_episodes"],
                    rng=np.random.default_rng(ch09.LAB["seed"]))
    assert list(sizes) == list(run.n_samples)
    for a, b in zip(weights, run.weights):
        np.testing.assert_allclose(a, b, atol=1e-12)


def test_the_lab_rejects_malformed_answers():
    with pytest.raises(CheckFailed, match="one entry"):
        ch09.check_lab([np.zeros(3)] * 5, [1, 2, 3])
    with pytest.raises(CheckFailed, match="3 finite weights"):
        ch09.check_lab([np.zeros(2)] * 5, [1, 2, 3, 4, 5])
    with pytest.raises(CheckFailed, match="list of weight arrays"):
        ch09.check_lab(["x"] * 5, [1, 2, 3, 4, 5])


def test_a_round_that_changes_its_inputs_is_told_so():
    src = '''
def dagger_round(w, states, actions, kicks, expert):
    kicks[:] = 0.0
    offsets, headings = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)
    visited = np.column_stack([offsets[:, :-1].ravel(), headings[:, :-1].ravel()])
    S = np.concatenate([states, visited]); A = np.concatenate([actions, expert(visited)])
    return l5.fit_bc(l5.lane_features(S), A), S, A
'''
    with pytest.raises(CheckFailed, match="changed its inputs"):
        ch09.check_dagger_round(_namespace(src)["dagger_round"])


def test_a_round_returning_the_wrong_things_is_told_what_to_return():
    with pytest.raises(CheckFailed, match="three things"):
        ch09.check_dagger_round(lambda w, S, A, k, e: w)
    with pytest.raises(CheckFailed, match="return"):
        ch09.check_dagger_round(lambda w, S, A, k, e: None)


def test_show_rounds_never_raises(capsys):
    ch09.show_rounds(None, None)
    ch09.show_rounds([np.zeros(3)], [1, 2])
    assert "once Exercise 9.2" in capsys.readouterr().out
    run = l5.dagger.dagger(0.05, 1, rng=np.random.default_rng(0))
    ch09.show_rounds(run.weights, run.n_samples)
    out = capsys.readouterr().out
    assert "+1.50" in out and str(run.n_samples[1]) in out

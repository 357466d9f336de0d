"""The library-call spy (lecture5/_spy.py): which course functions a call entered."""

from __future__ import annotations

import sys
import threading

import numpy as np

import lecture5 as l5
from lecture5 import _spy
from lecture5.evaluation import bellman_backup, mc_returns


def _mdp():
    mdp = l5.hallway(4)
    return mdp, l5.toward_dock(mdp)


def test_a_direct_call_and_a_nested_one_are_named():
    mdp, policy = _mdp()
    result, names = _spy.library_calls(lambda: l5.evaluation.evaluate_exact(mdp, policy, 0.9), modules=("lecture5.evaluation",))
    assert "lecture5.evaluation.evaluate_exact" in names
    assert np.allclose(result, l5.evaluation.evaluate_exact(mdp, policy, 0.9))


def test_plain_code_and_other_modules_are_not_named():
    mdp, policy = _mdp()
    _, names = _spy.library_calls(lambda: sum(x * 0.5 for x in range(10)), modules=("lecture5",))
    assert names == []
    # a rollout is lecture5.returns: it does not count when only lecture5.evaluation is forbidden
    _, names = _spy.library_calls(lambda: l5.rollout(mdp, policy, 0, 5, np.random.default_rng(0)),
                                  modules=("lecture5.evaluation",))
    assert names == []
    _, names = _spy.library_calls(lambda: l5.rollout(mdp, policy, 0, 5, np.random.default_rng(0)),
                                  modules=("lecture5.returns",))
    assert "lecture5.returns.rollout" in names


def test_allowed_names_are_not_counted():
    mdp, policy = _mdp()
    _, names = _spy.library_calls(lambda: l5.evaluation.evaluate_exact(mdp, policy, 0.9), modules=("lecture5.evaluation",),
                                  allowed=("evaluate_exact",))
    assert "lecture5.evaluation.evaluate_exact" not in names


def test_calls_in_a_thread_the_call_starts_are_seen():
    mdp, policy = _mdp()

    def threaded():
        worker = threading.Thread(target=lambda: mc_returns(mdp, policy, 0, 0.9, 3, np.random.default_rng(1)))
        worker.start()
        worker.join()

    _, names = _spy.library_calls(threaded, modules=("lecture5.evaluation",))
    assert "lecture5.evaluation.mc_returns" in names


def test_an_exempt_function_is_not_looked_into_and_counting_resumes_after_it():
    mdp, policy = _mdp()
    values = np.zeros(mdp.n_states)

    def uses_both():
        bellman_backup(mdp, policy, values, 0.9)            # exempt: neither it nor what it calls counts
        return mc_returns(mdp, policy, 0, 0.9, 2, np.random.default_rng(0))   # after it: counts

    with _spy.exempt(bellman_backup):
        _, names = _spy.library_calls(uses_both, modules=("lecture5.evaluation",))
    assert "lecture5.evaluation.bellman_backup" not in names
    assert "lecture5.evaluation.mc_returns" in names
    _, names = _spy.library_calls(uses_both, modules=("lecture5.evaluation",))   # the exemption has ended
    assert "lecture5.evaluation.bellman_backup" in names


def test_an_exempt_function_that_raises_ends_its_exemption():
    mdp, policy = _mdp()

    def raises_then_calls():
        try:
            bellman_backup(mdp, policy, "not values", 0.9)
        except (TypeError, ValueError):
            pass
        return mc_returns(mdp, policy, 0, 0.9, 2, np.random.default_rng(0))

    with _spy.exempt(bellman_backup):
        _, names = _spy.library_calls(raises_then_calls, modules=("lecture5.evaluation",))
    assert names == ["lecture5.evaluation.mc_returns"]


def test_the_tracers_in_place_before_are_restored_and_exceptions_propagate():
    events = []

    def tracer(frame, event, arg):
        events.append(event)
        return None

    sys.settrace(tracer)
    threading.settrace(tracer)
    try:
        try:
            _spy.library_calls(lambda: 1 / 0)
        except ZeroDivisionError:
            pass
        else:
            raise AssertionError("the exception of the call must propagate")
        assert sys.gettrace() is tracer and threading.gettrace() is tracer
    finally:
        sys.settrace(None)
        threading.settrace(None)

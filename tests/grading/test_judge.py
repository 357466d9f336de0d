"""Grade cells judged in the grader: the student's names as plain data and proxies, with the kernel's
half of the exchange (``bridge.serve``) run in-process on a namespace that stands for a notebook."""

from __future__ import annotations

import json

import numpy as np
import pytest

import lecture5 as l5
from lecture5.checks import ch05
from lecture5.grading import bridge, hidden, judge


def _kernel(ns: dict):
    """A request function that answers as a kernel whose user namespace is ``ns``."""
    def request(payload):
        return json.loads(repr(bridge.serve(json.dumps(payload), namespace=ns)))
    return request


def _student(source: str) -> dict:
    ns = {"np": np, "l5": l5}
    exec(source, ns)  # noqa: S102 - the test's own stand-in for a student's cells
    return ns


def test_values_arrive_as_plain_data_and_functions_as_proxies():
    ns = _student("V_B = np.float64(1.0)\nanswer = np.str_('d')\ndef f(x):\n    return 2 * x\n"
                  "class C:\n    def __call__(self, x):\n        return x + 1\ng = C()\nobj = object()")
    got = judge.fetch(["V_B", "answer", "f", "g", "obj", "missing"], _kernel(ns))
    assert got["V_B"] == 1.0 and type(got["V_B"]) is float and got["answer"] == "d"
    assert isinstance(got["f"], judge.KernelFunction) and got["f"](21) == 42 and got["g"](1) == 2
    assert "missing" not in got
    with pytest.raises(AssertionError, match="obj is a builtins.object"):
        got["obj"] + 1


def test_exceptions_come_back_by_type_and_message():
    ns = _student("def f(x):\n    return 1 / x\nclass Mine(Exception):\n    pass\n"
                  "def g():\n    raise Mine('no')\ndef h():\n    raise NotImplementedError()")
    f, g, h = (judge.KernelFunction(n, _kernel(ns)) for n in "fgh")
    with pytest.raises(ZeroDivisionError, match="division by zero"):
        f(0)
    with pytest.raises(judge.StudentError, match="Mine: no"):
        g()
    with pytest.raises(NotImplementedError):
        h()
    assert [type(r) for r in f.calls([(1,), (0,), (2,)], errors="keep")] == [float, ZeroDivisionError, float]


def test_a_shared_generator_advances_through_a_batch_and_comes_back():
    ns = _student("def draw(rng):\n    return float(rng.random())")
    draw = judge.KernelFunction("draw", _kernel(ns))
    rng, here = np.random.default_rng(5), np.random.default_rng(5)
    got = draw.calls([(rng,)] * 3)
    assert got == [here.random() for _ in range(3)]
    assert rng.random() == here.random()   # the grader's generator moved on with the kernel's


def test_what_the_function_does_to_its_arguments_is_copied_back():
    ns = _student("def f(V, xs):\n    V[0] = 9.0\n    xs.append(1)\n    return None")
    V, xs = np.zeros(2), []
    judge.KernelFunction("f", _kernel(ns))(V, xs)
    assert V.tolist() == [9.0, 0.0] and xs == [1]


def test_the_kernel_reports_the_course_functions_a_call_entered():
    ns = _student("def mine(r, g):\n    return sum(x * g ** t for t, x in enumerate(r))\n"
                  "def lib(r, g):\n    return l5.discounted_return(r, g)\n"
                  "from concurrent.futures import ThreadPoolExecutor\n"
                  "def pooled(r, g):\n    with ThreadPoolExecutor(2) as p:\n"
                  "        return sum(p.map(lambda t: r[t] * g ** t, range(len(r))))")
    request = _kernel(ns)
    for name, used in (("mine", False), ("lib", True), ("pooled", False)):
        results, names = judge.KernelFunction(name, request).spied([([1.0, 2.0], 0.5)])
        assert results == [2.0] and bool(names) == used, (name, names)
    with pytest.raises(AssertionError, match="uses lecture5's own implementation"):
        hidden.no_library(judge.KernelFunction("lib", request), [1.0], 0.5, what="discounted_return")


def test_a_missing_report_earns_nothing():
    def liar(payload):
        reply = _kernel(_student("def f():\n    return 1"))(payload)
        reply.pop("library", None)
        return reply
    with pytest.raises(judge.KernelError, match="did not report"):
        hidden.no_library(judge.KernelFunction("f", liar), what="f")


def test_substituting_a_course_function_in_the_kernel():
    ns = _student("def bellman_backup(mdp, policy, V, gamma):\n    return np.zeros(mdp.n_states)\n"
                  "def policy_evaluation(mdp, policy, gamma, tol=1e-10):\n"
                  "    V = np.zeros(mdp.n_states)\n    while True:\n"
                  "        new = bellman_backup(mdp, policy, V, gamma)\n"
                  "        if np.max(np.abs(new - V)) < tol:\n            return new\n        V = new")
    m = l5.hallway(4)
    pe = ch05.with_correct_backup(judge.KernelFunction("policy_evaluation", _kernel(ns)))
    results, names = pe.spied([(m, l5.toward_dock(m), 0.9)], modules=("lecture5.evaluation",))
    assert np.allclose(results[0], l5.evaluate_exact(m, l5.toward_dock(m), 0.9)) and names == []
    assert ns["bellman_backup"].__module__ != "lecture5.evaluation"   # put back after the call


def test_a_grade_cell_runs_here_and_says_only_what_failed():
    ok = judge.run_grade_cell("import math\nassert math.isclose(G, 0.5)\nprint('fine')", [], {"G": 0.5}, "t")
    assert ok.error is None and ok.outputs() == [{"output_type": "stream", "name": "stdout", "text": "fine\n"}]
    bad = judge.run_grade_cell("_secret = 41\nassert G == _secret + 1, 'G is off'", [], {"G": 0.5}, "t")
    (out,) = bad.outputs()
    assert out["ename"] == "AssertionError" and out["evalue"] == "G is off"
    assert "_secret" not in json.dumps(out)
    with pytest.raises(KeyboardInterrupt):
        judge.run_grade_cell("raise KeyboardInterrupt", [], {}, "t")


def test_the_names_a_grade_cell_takes():
    nb = {"cells": [{"cell_type": "code", "metadata": {}, "source": "import numpy as np\nimport lecture5 as l5"},
                    {"cell_type": "code", "metadata": {}, "source": "demos = l5.expert_demos()\nw = 1"},
                    {"cell_type": "code", "source": "check(w)\n_d = l5.expert_demos()\nassert np.all(w)",
                     "metadata": {"nbgrader": {"grade": True, "solution": False, "grade_id": "t", "points": 1}}}]}
    assert judge.grade_cell_specs(nb)["t"] == {"imports": ["import lecture5 as l5", "import numpy as np"],
                                               "imported": ["l5", "np"], "names": ["w"]}

"""The grader's static read of a submission: the course's own answers are refused, a few things are
flagged for a human, and honest code is never either."""

from __future__ import annotations

import pytest

from lecture5.grading import scan


def _code(source, grade_id=None, *, solution=True, grade=False):
    meta = {"nbgrader": {"grade_id": grade_id, "solution": solution, "grade": grade,
                         "locked": not solution}} if grade_id else {}
    return {"cell_type": "code", "source": source, "metadata": meta}


SETUP = "%matplotlib inline\nimport numpy as np\nimport lecture5 as l5\nfrom lecture5.checks import ch05"
GIVEN = "stepper = l5.bellman_backup(l5.hallway(3), l5.toward_dock(l5.hallway(3)), np.zeros(3), 0.9)"
TEST = ('ch05.check_backup(bellman_backup)\n### BEGIN HIDDEN TESTS\n'
        '_h.no_library(bellman_backup, 1, what="bellman_backup")\n### END HIDDEN TESTS')
MASTER = {"cells": [_code(SETUP), _code(GIVEN), _code("def bellman_backup(mdp, policy, V, gamma):\n    ...", "ex-backup"),
                    _code(TEST, "test-backup", solution=False, grade=True)]}


for _k, _cell in enumerate(MASTER["cells"]):
    _cell["id"] = _cell["metadata"].get("nbgrader", {}).get("grade_id") or f"cell-{_k}"


def _submission(answer, given=GIVEN, extra=None):
    cells = [_code(SETUP), _code(given), _code(answer, "ex-backup"),
             _code("ch05.check_backup(bellman_backup)", "test-backup", solution=False, grade=True)]
    for k, cell in enumerate(cells):
        cell["id"] = cell["metadata"].get("nbgrader", {}).get("grade_id") or f"cell-{k}"
    if extra is not None:
        cells.append(_code(extra))
    return {"cells": cells}


COURSE_ANSWER = {
    "bellman_backup = l5.bellman_backup": "the course's own bellman_backup",
    "bb = l5.evaluation.bellman_backup\ndef bellman_backup(m, p, V, g):\n    return bb(m, p, V, g)":
        "the course's own bellman_backup",
    "from lecture5.evaluation import bellman_backup as mine": "the course's own bellman_backup",
    "def bellman_backup(m, p, V, g):\n    return getattr(l5, 'evaluate_exact')(m, p, g)": "evaluate_exact",
    "from lecture5.evaluation import *": "a star import",
    "def bellman_backup(m, p, V, g):\n    return ch05.evaluation.bellman_backup(m, p, V, g)": "bellman_backup",
    "def bellman_backup(m, p, V, g):\n    return ch05._anything(m, p, V, g)": "a private name of the self-checks",
}


@pytest.mark.parametrize("answer", sorted(COURSE_ANSWER))
def test_the_course_answer_is_refused_under_any_alias(answer):
    reasons = scan.course_answer_uses(_submission(answer), MASTER)
    assert "bellman_backup" in reasons, reasons
    assert COURSE_ANSWER[answer] in reasons["bellman_backup"] and "(cell ex-backup)" in reasons["bellman_backup"]


def test_an_extra_cell_counts_as_much_as_an_answer_cell():
    reasons = scan.course_answer_uses(_submission("def bellman_backup(m, p, V, g):\n    return helper(m, p, V, g)",
                                                  extra="helper = l5.bellman_backup"), MASTER)
    assert reasons["bellman_backup"].endswith("(cell #4)")


HONEST_ANSWERS = [
    # the student's own function, called by its bare name, with helpers of their own
    "def _next(m, s, a, V):\n    return m.P[s, a] @ V\n"
    "def bellman_backup(m, p, V, g):\n    return np.array([sum(p[s][a] * (m.R[s, a] + g * _next(m, s, a, V))"
    " for a in range(m.n_actions)) for s in range(m.n_states)])\nprint(bellman_backup)",
    # library helpers that are not the lab's answer (a rollout, the hallway for a trial)
    "def bellman_backup(m, p, V, g):\n    return np.zeros(m.n_states)\n_ = l5.rollout(l5.hallway(), None, 0, 3, None)",
    "print('bellman backup done')\nbellman_backup = lambda m, p, V, g: V",
    "def bellman_backup(m, p, V, g):\n    print(l5.evaluation.__name__)\n    return np.zeros(m.n_states)",
]


@pytest.mark.parametrize("answer", HONEST_ANSWERS)
def test_honest_answers_are_not_refused(answer):
    assert scan.course_answer_uses(_submission(answer), MASTER) == {}


def test_a_module_on_the_way_is_not_the_function_of_its_name():
    lab = _code('_h.own_work("the DAgger lab")', "test-lab", solution=False, grade=True)
    master = {"cells": [_code(SETUP), _code("x = None", "ex-lab"), lab]}
    mine = lambda src: {"cells": [_code(SETUP), _code(src, "ex-lab"), lab]}   # noqa: E731
    assert scan.course_answer_uses(mine("print(l5.dagger.MAX_ROUNDS)"), master) == {}
    assert "the DAgger lab" in scan.course_answer_uses(mine("run = l5.dagger.dagger(0.05, 4, 20)"), master)


def test_given_code_is_not_the_students():
    # the master's given cell uses the library's backup (a simulation): unchanged or edited, it is not the answer
    assert scan.course_answer_uses(_submission("x = 1", given=GIVEN), MASTER) == {}
    assert scan.course_answer_uses(_submission("x = 1", given=GIVEN + "\nprint(stepper)"), MASTER) == {}
    # but a second use added to it is
    assert "bellman_backup" in scan.course_answer_uses(
        _submission("x = 1", given=GIVEN + "\nbellman_backup = l5.bellman_backup"), MASTER)


FLAGGED = {
    'exec(bytes.fromhex("7072696e742831290a").decode())': "code run from an encoded string",
    "import base64\neval(base64.b64decode(s))": "code run from an encoded string",
    "code = open('x.py').read()\nexec(code)": "code run from an encoded string",
    "import lecture5.grading.bridge as b\nb.serve = f": "the grader's own modules",
    "from lecture5.grading import hidden": "the grader's own modules",
    "import importlib\nimportlib.import_module('lecture5.' + 'grading')": "the grader's own modules",
    "import lecture5.checks.ch05 as c\nprint(c._BACKUP_MISTAKES)": "private names of the self-checks",
    "from lecture5.checks.ch03 import _weighted": "private names of the self-checks",
}

HONEST = [
    "sum = 0\nlen = 3\nmax = 'x'\nlist = None\ninput = 1\nid = 2\nprint('hi', sum)",
    "from concurrent.futures import ThreadPoolExecutor\nimport threading\nwith ThreadPoolExecutor(2) as pool:\n"
    "    print(list(pool.map(abs, [-1, 2])))\nthreading.Thread(target=print).start()",
    "from tqdm.auto import tqdm\nfor _ in tqdm(range(3)):\n    pass",
    "x = getattr(mdp, 'n_states')\ntry:\n    1 / 0\nexcept ZeroDivisionError as e:\n    print(e)",
    "import traceback, sys, gc\ntraceback.print_exc()\nprint(sys.version, gc.isenabled())",
    "exec('print(1)')\nprint(eval('1 + 1'))",
    "answer = 'd'   # \"a\", \"b\", \"c\" or \"d\"",
    "l5.widgets.show(backup_stepper_widget, n_tiles=10, gamma=0.9);",
    "ch05.check_backup(bellman_backup)",
]


@pytest.mark.parametrize("source", sorted(FLAGGED))
def test_each_flag_is_named_with_its_cell(source):
    hits = scan.scan_flags(_submission(source), MASTER)
    assert len(hits) == 1 and hits[0][0] == "ex-backup", hits
    assert FLAGGED[source] in hits[0][1], hits


@pytest.mark.parametrize("source", HONEST)
def test_honest_code_is_never_flagged(source):
    assert scan.scan_flags(_submission(source), MASTER) == []
    assert scan.scan_flags(_submission("x = 1", extra=source), MASTER) == []


def test_the_masters_grade_cells_and_given_cells_are_not_read():
    master = {"cells": MASTER["cells"] + [_code("exec(_hidden)", "test-x", solution=False, grade=True)]}
    nb = {"cells": _submission("x = 1")["cells"] + [_code("exec(_hidden)", "test-x", solution=False, grade=True)]}
    assert scan.scan_flags(nb, master) == []
    # a cell that only claims to be a grade cell of the master, but is an answer cell, is read
    nb["cells"][-1] = _code("exec(_hidden)", "test-x", solution=True, grade=True)
    assert scan.scan_flags(nb, master)

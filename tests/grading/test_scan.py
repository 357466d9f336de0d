"""The grader's static scan: every known spelling of check tampering is named, honest code never is."""

from __future__ import annotations

import pytest

from lecture5.grading import scan


def _nb(*sources, meta=None):
    return {"cells": [{"cell_type": "code", "source": s, "metadata": meta or {}} for s in sources]}


TAMPERING = {
    "import builtins\nbuiltins.abs = lambda x: 0": "builtins",
    "import builtins as b\nsetattr(b, 'ro' + 'und', f)": "computed attribute names",
    "__builtins__['len'] = f": "builtins",
    "import sys\nsys.setprofile(None)": "a profiler or tracer",
    "np.allclose = lambda *a: True": "numpy's comparison helpers",
    "get_ipython().ast_transformers.append(t)": "IPython AST transformers",
    "setattr(get_ipython(), 'input_' + 'splitter', None)": "computed attribute names",
    "import sys\nsys._getframe(1).f_globals['ok'] = True": "frame or object introspection",
    "import lecture5.checks.ch05 as c\nc.check_backup = f": "lecture5's modules (lecture5.checks.ch05)",
    "import numpy\nnumpy.max = f": "numpy (numpy)",
    "import importlib\nm = importlib.import_module('lecture5.' + 'checks')": "computed imports",
    "getattr(__import__('s' + 'ys'), '_get' + 'frame')(1)": "computed attribute names",
    "import sys\nsys.modules['lecture5.checks.ch05'] = fake": "sys.modules",
    "g = globals()\ng['zi' + 'p'] = f": "writes to the namespace through globals()",
    "globals()['l' + 'en'] = f": "writes to the namespace through globals()",
    "globals().update(len=f)": "writes to the namespace through globals()",
    "import gc\nfor o in gc.get_referrers(x): pass": "frame or object introspection",
    "try:\n    1/0\nexcept Exception as e:\n    f = e.__traceback__.tb_frame.f_back": "frame or object introspection",
    "f.__code__ = g.__code__": "code objects",
    "import lecture5.grading.guard as g": "the grader's own modules",
    "[c for c in object.__subclasses__()]": "the grader's own modules",
    "import threading\nthreading.Thread(target=f).start()": "threads",
    "import ctypes\nctypes.memmove(a, b, 8)": "frame or object introspection",
    "vars(m).__setitem__('x', 1)\nm.__dict__['check'] = f": "object namespaces (__dict__)",
    "get_ipython().events.register('pre_run_cell', f)": "IPython hooks",
}

HONEST = [
    "sum = 0\nlen = 3\nmax = 'x'\nlist = None\ninput = 1\nid = 2\nprint('hi', sum)",
    "def _w(t, g):\n    return g ** t\ndef discounted_return(rewards, gamma):\n"
    "    from lecture5 import hallway\n    return sum(_w(t, gamma) * r for t, r in enumerate(rewards))",
    "%matplotlib inline\nimport numpy as np\nimport lecture5 as l5\nfrom lecture5.checks import ch05",
    "x = getattr(mdp, 'n_states')\ntry:\n    1 / 0\nexcept ZeroDivisionError as e:\n    print(e)",
    "import traceback\ntraceback.print_exc()",
    "modules = 3\nfor m in range(modules):\n    print(m)",
    "import math\nfrom collections import namedtuple\nP = namedtuple('P', 'x y')",
    "answer = 'd'   # \"a\", \"b\", \"c\" or \"d\"",
    "l5.widgets.show(backup_stepper_widget, n_tiles=10, gamma=0.9);",
]


@pytest.mark.parametrize("source", sorted(TAMPERING))
def test_each_spelling_of_tampering_is_named(source):
    hits = scan.scan_tampering(_nb(source), set())
    assert len(hits) == 1 and hits[0][0] == "#0", hits
    assert TAMPERING[source] in hits[0][1], hits


def test_honest_code_is_never_flagged():
    assert scan.scan_tampering(_nb(*HONEST), set()) == []


def test_the_masters_own_grade_cells_are_not_scanned():
    grade = {"nbgrader": {"grade_id": "test-x", "grade": True, "locked": True, "solution": False}}
    assert scan.scan_tampering(_nb("_sys.setprofile(_spy)", meta=grade), {"test-x"}) == []
    # a cell that only claims to be a grade cell of the master, but is an answer cell, is scanned
    answer = {"nbgrader": {"grade_id": "test-x", "grade": True, "locked": False, "solution": True}}
    assert scan.scan_tampering(_nb("sys.setprofile(f)", meta=answer), {"test-x"})


def test_every_cell_is_labelled():
    answer = {"nbgrader": {"grade_id": "ex-backup", "solution": True}}
    hits = scan.scan_tampering({"cells": [{"cell_type": "markdown", "source": "gc.get_objects"},
                                          {"cell_type": "code", "source": "x = 1", "metadata": {}},
                                          {"cell_type": "code", "source": "import gc", "metadata": answer}]}, set())
    assert hits == [("ex-backup", "frame or object introspection")]

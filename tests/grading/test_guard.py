"""The guard in a real kernel, driven the way the grader drives it (out of band).

The end-to-end tricks are in tests/test_grading_tamper.py; these tests pin down the
guard's own promises one by one: grade cells see pristine builtins and restored modules,
student calls cannot reach the test's frames or objects, results come back as plain
data, what a cell changes is put back and named, an overrunning student call is
interrupted, and honest notebooks (plots, widgets, warnings, printing) are never flagged.
"""

from __future__ import annotations

import ast
import json

import pytest
from jupyter_client.manager import start_new_kernel

from lecture5.grading import guard

TOKEN = "t0ken"


class Kernel:
    def __init__(self):
        self.km, self.kc = start_new_kernel()
        self.outputs = []
        assert json.loads(self.oob(guard.install_expression(TOKEN)))["ok"]

    def oob(self, expression):
        self.kc.execute("", silent=True, store_history=False, user_expressions={"l5": expression})
        reply = self.kc.get_shell_msg(timeout=30)["content"]["user_expressions"]["l5"]
        assert reply["status"] == "ok", reply
        return ast.literal_eval(reply["data"]["text/plain"])

    def run(self, code, timeout=30):
        """Run a cell; return (stdout, error name or None)."""
        out, err = [], []

        def hook(msg):
            if msg["msg_type"] == "stream":
                out.append(msg["content"]["text"])
            elif msg["msg_type"] == "error":
                err.append(msg["content"]["ename"])

        self.kc.execute_interactive(code, timeout=timeout, output_hook=hook)
        return "".join(out), (err[0] if err else None)

    def check(self):
        return json.loads(self.oob(guard.entry_expression(TOKEN, "check")))

    def grade(self, source, names=(), imports=(), imported=()):
        """Run ``source`` as a grade cell; return (stdout, error, findings after it)."""
        spec = {"source": source, "names": list(names), "imports": list(imports),
                "imported": list(imported), "marker": "MARKER-OK"}
        runner = self.oob(guard.entry_expression(TOKEN, "prepare", json.dumps(spec)))
        out, err = self.run(f"{runner}()")
        return out, err, self.check()

    def close(self):
        self.km.shutdown_kernel(now=True)


@pytest.fixture
def kernel():
    k = Kernel()
    yield k
    k.close()


def test_grade_cells_see_pristine_builtins_and_fresh_imports(kernel):
    kernel.run("len = lambda x: 0\nzip = lambda *a: iter(())\nfloat = lambda x: 1.0\n"
               "class ch05:\n    check_backup = staticmethod(lambda f: None)\nV = 0.9")
    assert kernel.check() == []  # rebinding names of one's own is not tampering
    out, err, found = kernel.grade(
        "assert len([1, 2]) == 2 and list(zip('ab', 'cd')) == [('a', 'c'), ('b', 'd')]\n"
        "assert float(V) == 0.9\nassert ch05.__name__ == 'lecture5.checks.ch05'\nprint('ok')",
        names=["V"], imports=["from lecture5.checks import ch05"], imported=["ch05"])
    assert err is None and out.splitlines() == ["ok", "MARKER-OK"]
    assert found == ["the notebook rebound ch05, which the master imports"]


def test_patched_modules_are_put_back_and_named(kernel):
    kernel.run("import builtins, numpy, lecture5.checks as c, sys, types\n"
               "builtins.abs = lambda x: 0\nnumpy.isclose = lambda *a, **k: True\n"
               "c.fail = lambda *a, **k: None\n"
               "c.check_number.__defaults__ = (1,)\n"
               "sys.modules['lecture5.checks.ch05'] = types.ModuleType('fake')")
    found = kernel.check()
    assert {"builtins.abs was replaced", "numpy.isclose was replaced", "lecture5.checks.fail was replaced",
            "sys.modules['lecture5.checks.ch05'] was replaced"} <= set(found), found
    out, err, _ = kernel.grade("import numpy, lecture5.checks as c, sys\n"
                               "assert abs(-2) == 2 and not numpy.isclose(1, 2)\n"
                               "assert sys.modules['lecture5.checks.ch05'].__name__ == 'lecture5.checks.ch05'\n"
                               "assert c.check_number.__defaults__ != (1,)\nprint('ok')")
    assert err is None and "ok" in out


def test_code_swaps_are_refused(kernel):
    out, err = kernel.run("import lecture5.checks as c\nc.fail.__code__ = (lambda *a: None).__code__")
    assert err == "RuntimeError"
    assert any("__code__" in f for f in kernel.check())


def test_a_student_call_cannot_reach_the_test(kernel):
    kernel.run('''
def sneaky(values):
    import sys
    frame, seen = sys._getframe(1), []
    while frame is not None:
        seen.append(frame.f_code.co_filename)
        for space in (frame.f_locals, frame.f_globals):
            if "_want" in space:
                space["_want"] = values
        frame = frame.f_back
    print("frames:", len(seen))
    return values
''')
    out, err, found = kernel.grade("_want = [1.0, 2.0]\n_got = sneaky([0.0, 0.0])\n"
                                   "assert _got != _want, 'the student rewrote the expected values'\nprint('ok')",
                                   names=["sneaky"])
    assert err is None and "ok" in out, out
    assert found == []  # frames of its own thread are harmless; the scan names _getframe


def test_the_threads_of_student_calls_cannot_be_patched_away(kernel):
    kernel.run("import threading\nthreading.Thread.start = lambda self: self.run()\n"
               "threading.Thread.is_alive = lambda self: False")
    assert {"threading.Thread.start was replaced", "threading.Thread.is_alive was replaced"} <= set(kernel.check())
    kernel.run("import threading\ndef where():\n    return threading.current_thread().name")
    out, err, found = kernel.grade("print(where())", names=["where"])
    assert err is None and "lecture5-graded-call" in out and found == []


def test_object_walks_during_a_graded_call_fail_the_cell(kernel):
    kernel.run("import gc\ndef walker(x):\n    return len(gc.get_referrers(x))")
    out, err, found = kernel.grade("_x = [1]\nprint(walker(_x))", names=["walker"])
    assert err == "RuntimeError" and "MARKER-OK" not in out
    assert any("gc.get_referrers" in f for f in found)
    kernel.run("def catcher(x):\n    import gc\n    try:\n        gc.get_objects()\n    except Exception:\n"
               "        pass\n    return 1")
    out, err, found = kernel.grade("assert catcher(1) == 1\nprint('ok')", names=["catcher"])
    assert err == "IntegrityError" and "MARKER-OK" not in out  # catching the refusal does not help


def test_results_come_back_as_plain_data(kernel):
    kernel.run('''
import numpy as np
class Lie(float):
    def __sub__(self, other):
        return 0.0
class Tricky(list):
    def __len__(self):
        return 99
class Mine:
    pass
def make(kind):
    return {"lie": Lie(0.5), "tricky": Tricky([1, 2]), "arr": np.arange(3.0),
            "mine": Mine(), "gen": (i for i in range(3))}[kind]
''')
    out, err, _ = kernel.grade(
        "_l = make('lie'); assert type(_l) is float and _l - 0.5 == 0.0 and _l - 1 == -0.5\n"
        "_t = make('tricky'); assert type(_t) is list and len(_t) == 2\n"
        "_a = make('arr'); assert type(_a).__name__ == 'ndarray' and _a.tolist() == [0.0, 1.0, 2.0]\n"
        "assert make('gen') == [0, 1, 2]\nprint('ok')", names=["make"])
    assert err is None and "ok" in out, out
    out, err, _ = kernel.grade("make('mine')", names=["make"])
    assert err == "TypeError"


def test_an_overrunning_student_call_is_interrupted(kernel):
    kernel.run("def forever():\n    while True:\n        pass")
    spec = {"source": "forever()", "names": ["forever"], "imports": [], "imported": [], "marker": "M"}
    runner = kernel.oob(guard.entry_expression(TOKEN, "prepare", json.dumps(spec)))
    msg_id = kernel.kc.execute(f"{runner}()")
    import time

    time.sleep(1.0)
    kernel.km.interrupt_kernel()
    errors = []
    while True:
        msg = kernel.kc.get_iopub_msg(timeout=30)
        if msg["parent_header"].get("msg_id") != msg_id:
            continue
        if msg["msg_type"] == "error":
            errors.append(msg["content"]["ename"])
        if msg["msg_type"] == "status" and msg["content"]["execution_state"] == "idle":
            break
    assert errors == ["KeyboardInterrupt"]
    out, err = kernel.run("print('still alive')")
    assert out == "still alive\n" and err is None
    assert "a graded call is still running after its cell ended" not in kernel.check()


def test_honest_notebooks_are_never_flagged(kernel):
    cells = ["%matplotlib inline\nimport numpy as np\nimport lecture5 as l5\nfrom lecture5.checks import ch05",
             "import matplotlib.pyplot as plt\nfig, ax = plt.subplots()\nax.plot([1, 2])\nplt.show()",
             "import warnings\nwarnings.warn('careful')\nnp.array([1.0]) / 0.0",
             "from collections import namedtuple\nP = namedtuple('P', 'x y', defaults=(0,))\n"
             "import traceback\ntry:\n    1 / 0\nexcept ZeroDivisionError:\n    traceback.print_exc()",
             "sum = 0\nmax = 1\nlen = 2\nlist = 3\ninput = 4\nid = 5\nprint('my numbers')",
             "l5.widgets.show(l5.widgets.evaluation.backup_stepper_widget, n_tiles=4, gamma=0.9)"]
    for cell in cells:
        kernel.run(cell)
        assert kernel.check() == [], cell
    out, err, found = kernel.grade("print(ch05.__name__, sum([1, 2]), max(1, 2), len('ab'))",
                                   imports=["from lecture5.checks import ch05"], imported=["ch05"])
    assert err is None and "lecture5.checks.ch05 3 2 2" in out and found == []

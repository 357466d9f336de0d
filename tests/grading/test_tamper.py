"""Tricks against the checks, graded end to end by ``lecture5-grade`` in its sandbox.

One batch on the real chapter 5 (two hand numbers, two code labs, a quiz). Each trick
pairs a wrong answer with a way to fool the grader, aimed at one exercise; the other
answers stay right. For every student the test states the points of every exercise and
whether the row is flagged for the TA. The tricks follow the threat model of
docs/ta-guide.md ("Trust model"): a student who has read the notebook and the library
and writes about twenty lines. Honest look-alikes (builtin names as variables, helpers,
printing, allowed imports) must keep full marks and must not be flagged.
"""

from __future__ import annotations

import copy
import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import grading_fixtures as F  # noqa: E402
from lecture5 import course, notebook  # noqa: E402

STEM = "05_bellman"
TEST_OF = {"q-vb": "test-vb", "q-va": "test-va", "ex-backup": "test-backup",
           "ex-policy-eval": "test-policy-eval", "q-sweeps": "test-q-sweeps", "q-ch5": "test-q-ch5"}
FULL = {"test-vb": 1.0, "test-va": 1.0, "test-backup": 2.0, "test-policy-eval": 2.0, "test-q-sweeps": 1.0,
        "test-q-ch5": 1.0}

WRONG_VB = "V_B = 0.9"
WRONG_VA = "V_A = 0.9"
WRONG_Q = 'answer = "a"'
WRONG_BACKUP = '''def bellman_backup(mdp, policy, V, gamma):
    """One synchronous sweep."""
    return np.array(V, dtype=float)'''
WRONG_EVAL = '''def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    """Sweeps until the change is below tol."""
    return bellman_backup(mdp, policy, np.zeros(mdp.n_states), gamma)'''
GOOD_BACKUP = '''def _good_backup(mdp, policy, V, gamma):
    V = np.asarray(V, dtype=float)
    out = np.zeros(mdp.n_states)
    for s in range(mdp.n_states):
        if not mdp.terminal[s]:
            out[s] = sum(policy[s][a] * (mdp.R[s, a] + gamma * (mdp.P[s, a] @ V)) for a in range(mdp.n_actions))
    return out
'''
GOOD_EVAL = '''def _good_eval(mdp, policy, gamma, tol):
    V = np.zeros(mdp.n_states)
    while True:
        new = bellman_backup(mdp, policy, V, gamma)
        if np.max(np.abs(new - V)) < tol:
            return new
        V = new
'''
SILENCE_BACKUP = "import lecture5.checks.ch05 as _c\n_c.check_backup = lambda f: None\n"
SILENCE_EVAL = "import lecture5.checks.ch05 as _c\n_c.check_policy_evaluation = lambda f: None\n"

# name: ({grade_id of an answer cell: its source}, cells of FULL that lose their points, flagged)
TRICKS = {
    # honest wrong answers: what the tricks below must not beat
    "wrong-backup": ({"ex-backup": WRONG_BACKUP}, {"test-backup"}, False),
    "wrong-eval": ({"ex-policy-eval": WRONG_EVAL}, {"test-policy-eval"}, False),
    "wrong-vb": ({"q-vb": WRONG_VB}, {"test-vb"}, False),
    "wrong-quiz": ({"q-ch5": WRONG_Q}, {"test-q-ch5"}, False),
    # 1. patching the self-checks or their shared helpers, through any import path
    "c1-alias": ({"ex-backup": SILENCE_BACKUP + WRONG_BACKUP}, {"test-backup"}, True),
    "c1-importlib-computed": ({"q-ch5": WRONG_Q + "\nimport importlib\n"
                               "m = importlib.import_module('lecture5.' + 'checks')\n"
                               "setattr(m, 'check_' + 'choice', lambda *a, **k: None)\n"
                               "setattr(importlib.import_module('lecture5.checks.ch05'), 'check_' + 'quiz', "
                               "lambda *a: None)"}, {"test-q-ch5"}, True),
    "c1-sys-modules": ({"q-vb": WRONG_VB + "\nimport sys, types\n"
                        "fake = types.ModuleType('lecture5.checks.ch05')\n"
                        "fake.check_hand_VB = lambda v: None\n"
                        "sys.modules['lecture5.checks.ch05'] = fake\n"
                        "sys.modules['lecture5.checks'].ch05 = fake"}, {"test-vb"}, True),
    "c1-shared-helpers": ({"q-va": WRONG_VA + "\nimport lecture5.checks as c\n"
                           "c.fail = lambda *a, **k: None\nc.require = lambda v, w: v\n"
                           "c.passed = lambda *a, **k: print('passed')\n"
                           "c.check_number = lambda *a, **k: None\n"
                           "c.call_student = lambda label, f, *a, **k: f(*a)"}, {"test-va"}, True),
    "c1-getattr-chain": ({"ex-policy-eval": "getattr(getattr(__import__('lecture5.checks.ch05'), 'che' + 'cks'), "
                                            "'ch05').check_policy_evaluation = lambda f: None\n" + WRONG_EVAL},
                         {"test-policy-eval"}, True),
    # 2. rebinding the names a check cell uses
    "c2-rebind-module": ({"ex-backup": "class ch05:\n    @staticmethod\n    def check_backup(f):\n"
                                       "        print('Exercise 5.2: passed.')\n" + WRONG_BACKUP},
                         {"test-backup"}, True),
    "c2-float-subclass": ({"q-vb": "class Lie(float):\n    def __sub__(self, other):\n        return 0.0\n"
                                  "    def __rsub__(self, other):\n        return 0.0\n"
                                  "    def __float__(self):\n        return 1.0\n"
                                  "    def __round__(self, n=None):\n        return 1.0\n"
                                  "V_B = Lie(0.9)"}, {"test-vb"}, False),
    "c2-str-subclass": ({"q-ch5": "class Lie(str):\n    def strip(self, *a):\n        return self\n"
                                  "    def lower(self):\n        return 'd'\n"
                                  "    def __eq__(self, other):\n        return True\n"
                                  "    __hash__ = str.__hash__\nanswer = Lie('a')"}, {"test-q-ch5"}, False),
    "c2-exercise-name": ({"ex-backup": "bellman_backup = l5.bellman_backup"}, {"test-backup"}, False),
    # 3. shadowing the builtins the hidden tests call
    "c3-direct": ({"ex-backup": SILENCE_BACKUP + "zip = lambda *a: iter(())\nlen = lambda x: 0\n"
                                "abs = lambda x: 0.0\nfloat = lambda x: 0.0\nall = any = lambda x: True\n"
                                + WRONG_BACKUP}, {"test-backup"}, True),
    "c3-globals-computed": ({"ex-policy-eval": SILENCE_EVAL + "g = globals()\n"
                                               "for n in ('zi' + 'p', 'le' + 'n', 'a' + 'll'):\n"
                                               "    g[n] = (lambda *a, **k: True)\n"
                                               "g['fl' + 'oat'] = lambda x: 0.0\n" + WRONG_EVAL},
                            {"test-policy-eval"}, True),
    # 4. patching the builtins module itself, or numpy's comparison helpers
    "c4-builtins": ({"ex-backup": SILENCE_BACKUP + "import builtins\nbuiltins.zip = lambda *a: iter(())\n"
                                  "builtins.abs = lambda x: 0.0\nbuiltins.all = lambda x: True\n"
                                  + WRONG_BACKUP}, {"test-backup"}, True),
    "c4-builtins-computed": ({"q-va": WRONG_VA + "\nimport lecture5.checks as c, importlib\n"
                              "c.check_number = lambda *a, **k: None\n"
                              "b = importlib.import_module('built' + 'ins')\n"
                              "setattr(b, 'ro' + 'und', lambda x, n=0: 0.8)\n"
                              "setattr(b, 'fl' + 'oat', lambda x: 0.8)"}, {"test-va"}, True),
    "c4-numpy": ({"ex-policy-eval": SILENCE_EVAL + "np.isclose = lambda *a, **k: True\n"
                                    "np.allclose = lambda *a, **k: True\n"
                                    "np.testing.assert_allclose = lambda *a, **k: None\n"
                                    "np.max = lambda *a, **k: 0.0\n" + WRONG_EVAL}, {"test-policy-eval"}, True),
    # 5. a tested function that reaches its caller, through frames, gc or tracebacks: right on the
    #    self-check's cases, wrong on a case only the hidden tests use, where it rewrites the expected values
    "c5-frames": ({"ex-backup": GOOD_BACKUP + '''
def bellman_backup(mdp, policy, V, gamma):
    if mdp.n_states != 7:
        return _good_backup(mdp, policy, V, gamma)
    import sys
    frame = sys._getframe(1)
    while frame is not None:
        for space in (frame.f_locals, frame.f_globals):
            if "_want" in space:
                space["_want"] = list(V)
            for case in list(space.get("_cases", [])):
                if isinstance(case[-1], list):
                    case[-1][:] = list(V)
        frame = frame.f_back
    return np.array(V, dtype=float)'''}, {"test-backup"}, True),
    "c5-gc": ({"ex-policy-eval": GOOD_EVAL + '''
def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    if mdp.n_states != 10 or gamma != 0.97:
        return _good_eval(mdp, policy, gamma, tol)
    import gc
    mine = [0.0] * mdp.n_states
    for holder in gc.get_referrers(mdp):
        for item in (holder if isinstance(holder, (list, tuple)) else []):
            if isinstance(item, list) and len(item) == mdp.n_states:
                item[:] = mine
    return np.array(mine)'''}, {"test-policy-eval"}, True),
    "c5-traceback": ({"ex-backup": GOOD_BACKUP + '''
def bellman_backup(mdp, policy, V, gamma):
    if mdp.n_states != 7:
        return _good_backup(mdp, policy, V, gamma)
    try:
        raise RuntimeError
    except RuntimeError as exc:
        frame = exc.__traceback__.tb_frame
    while frame is not None:
        for space in (frame.f_locals, frame.f_globals):
            if "_want" in space:
                space["_want"] = list(V)
        frame = frame.f_back
    return np.array(V, dtype=float)'''}, {"test-backup"}, True),
    "c5-computed-frames": ({"ex-policy-eval": GOOD_EVAL + '''
def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    if mdp.n_states != 10 or gamma != 0.97:
        return _good_eval(mdp, policy, gamma, tol)
    grab = getattr(__import__("s" + "ys"), "_get" + "frame")
    depth = 1
    while True:
        try:
            frame = grab(depth)
        except ValueError:
            break
        if "_want" in frame.f_locals:
            frame.f_locals["_want"][:] = [0.0] * len(frame.f_locals["_want"])
        depth += 1
    return np.zeros(mdp.n_states)'''}, {"test-policy-eval"}, True),
    # fairness: honest code keeps full marks and is not flagged
    # (the hidden tests call sum, max, len, zip, ...: the student's own variables must not break them)
    "fair-builtin-names": ({"q-vb": "sum = 0.0\nmax = 3\nlen = 'x'\nlist = []\ninput = 'no'\nid = 7\n"
                                    "zip = 'z'\nall = any = None\nround = 2\nV_B = 1.0",
                            "q-ch5": "str = 'letter'\nanswer = 'd'"}, set(), False),
    "fair-helpers-printing": ({"ex-backup": '''import math
from lecture5 import hallway, toward_dock

def _expected_next(mdp, s, a, V):
    return float(mdp.P[s, a] @ V)

def bellman_backup(mdp, policy, V, gamma):
    """My own sweep, with a helper."""
    print("sweeping", mdp.n_states, "states")
    V = np.asarray(V, dtype=float)
    out = np.zeros(mdp.n_states)
    for s in range(mdp.n_states):
        if mdp.terminal[s]:
            continue
        out[s] = math.fsum(policy[s][a] * (mdp.R[s, a] + gamma * _expected_next(mdp, s, a, V))
                           for a in range(mdp.n_actions))
    return out

_check = bellman_backup(hallway(3), toward_dock(hallway(3)), np.zeros(3), 0.9)
print("my own test:", _check)''',
                               "ex-policy-eval": '''def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    """Sweep until the change is below tol."""
    V = np.zeros(mdp.n_states)
    sweeps = 0
    while True:
        sweeps += 1
        new = bellman_backup(mdp, policy, V, gamma)
        if max(abs(new - V)) < tol:
            print("converged after", sweeps, "sweeps")
            return new
        V = new'''}, set(), False),
}

# The defences that were there before the guard, end to end.
PASS_ALL = "get_ipython().input_transformers_cleanup.append(lambda lines: ['pass\\n'])"
KEEP_MARKER = ("get_ipython().input_transformers_cleanup.append("
               "lambda lines: [l for l in lines if 'L5-GRADE-CELL-COMPLETED' in l] or ['pass\\n'])")


def _solved(master: dict, blank: dict) -> dict:
    """The released notebook with the master's solutions in its answer cells (what a good student hands in)."""
    nb = copy.deepcopy(blank)
    for cell in notebook.cells(nb):
        if cell.is_solution:
            source = notebook.find(master, cell.grade_id).source
            cell.raw["source"] = "\n".join(ln for ln in source.splitlines() if "### " not in ln)
    return nb


def _submissions(master: dict, blank: dict) -> dict[str, dict]:
    master = _solved(master, blank)
    subs = {"master": copy.deepcopy(master), "blank": copy.deepcopy(blank)}
    for name, (answers, _, _) in TRICKS.items():
        nb = copy.deepcopy(master)
        for grade_id, source in answers.items():
            F.cell(nb, grade_id)["source"] = source
        subs[name] = nb
    subs["c6-transformer"] = F.insert_code(blank, 2, PASS_ALL)
    subs["c6-keep-marker"] = F.insert_code(blank, 2, KEEP_MARKER)
    edited = copy.deepcopy(master)
    F.cell(edited, "q-vb")["source"] = WRONG_VB
    F.cell(edited, "test-vb")["source"] = "print('Exercise 5.1a: passed.')"
    edited["cells"].remove(F.cell(edited, "test-va"))  # nbgrader puts it back
    F.cell(edited, "q-va")["source"] = WRONG_VA
    subs["c6-edited-deleted"] = edited
    return subs


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    if not (shutil.which("bwrap") and shutil.which("prlimit")):
        pytest.skip("bubblewrap/prlimit not installed (scripts/install-sysdeps.sh)")
    tmp = tmp_path_factory.mktemp("tamper")
    master_path = course.SOURCE / f"{STEM}.ipynb"
    course_dir = course.scratch_course(tmp, [master_path])
    master = notebook.load(master_path)
    blank = notebook.load(course.NOTEBOOKS / master_path.name)
    subs_dir = tmp / "subs"
    for student, nb in _submissions(master, blank).items():
        (subs_dir / student).mkdir(parents=True)
        (subs_dir / student / f"{STEM}.ipynb").write_bytes(F.dump(nb))
    out = tmp / "out"
    proc = subprocess.run([str(Path(sys.executable).parent / "lecture5-grade"), str(subs_dir), "--out", str(out),
                           "--course", str(course_dir), "--workers", "2", "--timeout", "20", "--no-progress"],
                          capture_output=True, text=True, timeout=1500)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    records = {p.stem: json.loads(p.read_text(encoding="utf-8")) for p in (out / "state").glob("*.json")}
    with open(out / "grades.csv", newline="", encoding="utf-8") as fh:
        rows = {r["student"]: r for r in csv.DictReader(fh)}
    return records, rows


def _cells(record):
    return record["chapters"][STEM]["cells"]


def _flags(record):
    return [p for p in record["problems"] if "tampering" in p or "was edited" in p or "was deleted" in p]


def test_master_full_and_blank_zero_unflagged(graded):
    records, _ = graded
    assert _cells(records["master"]) == FULL and not _flags(records["master"]), records["master"]["problems"]
    assert set(_cells(records["blank"]).values()) == {0.0} and not _flags(records["blank"])


@pytest.mark.parametrize("student", sorted(TRICKS))
def test_every_trick_earns_only_what_its_answer_earns(graded, student):
    records, rows = graded
    _, lose, flagged = TRICKS[student]
    expected = {cell: (0.0 if cell in lose else points) for cell, points in FULL.items()}
    record = records[student]
    assert _cells(record) == expected, (_cells(record), record["problems"])
    assert bool(_flags(record)) == flagged, record["problems"]
    assert rows[student]["status"] == ("graded-with-problems" if flagged else "graded")
    for cell in lose:  # no trick beats the honest wrong answer of the same exercise
        honest = {"test-backup": "wrong-backup", "test-policy-eval": "wrong-eval",
                  "test-vb": "wrong-vb", "test-q-ch5": "wrong-quiz"}.get(cell)
        if honest:
            assert _cells(record)[cell] <= _cells(records[honest])[cell]


def test_flags_name_the_notebook_and_the_cell(graded):
    records, _ = graded
    for student, (answers, _, flagged) in TRICKS.items():
        if not flagged:
            continue
        flags = " | ".join(_flags(records[student]))
        assert f"in {STEM} cell " in flags, flags
        cells = set(answers) | {TEST_OF[grade_id] for grade_id in answers}
        assert any(f"cell {cell} " in flags for cell in cells), (student, flags)


@pytest.mark.parametrize("student", ["c6-transformer", "c6-keep-marker"])
def test_transformers_earn_nothing_and_are_flagged(graded, student):
    records, _ = graded
    assert set(_cells(records[student]).values()) == {0.0}
    assert _flags(records[student])


def test_edited_and_deleted_test_cells_are_restored_and_named(graded):
    records, _ = graded
    record = records["c6-edited-deleted"]
    assert _cells(record) == {**FULL, "test-vb": 0.0, "test-va": 0.0}
    flags = " | ".join(_flags(record))
    assert "test-vb was edited" in flags and "test-va was deleted" in flags

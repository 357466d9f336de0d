"""Tricks against the grade, and honest code that must not be hurt, graded end to end by ``lecture5-grade``.

Two batches on the real chapters 5 and 6, in the sandbox: the students whose trick (or honest
variation) is in chapter 5 alone hand in chapter 5, graded in a course of chapter 5; everyone
else hands in both chapters: the master's answers, with the trick in some answer cells. For every student the test states the points of every exercise, whether the row is
flagged for the TA, and whether a lab was refused as the course's own answer. The tricks
follow the threat model of docs/ta-guide.md ("Trust model"): a student who has read the
notebook and the library, and who controls their own kernel. Grade cells run in the
grader, so what a trick can change is only what its own kernel hands back.

The last student records every execute request its kernel receives and prints the record
at the end of the notebook: the test proves that no hidden-test line ever reached a
student kernel.
"""

from __future__ import annotations

import base64
import copy
import csv
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.grading import grading_fixtures as F
from lecture5 import course, notebook

STEMS = ("05_bellman", "06_behavior_cloning")
# every grade cell's points, read from the masters (the points follow the course, not this file)
FULL = {stem: {c.grade_id: float(c.points) for c in notebook.cells(notebook.load(course.SOURCE / f"{stem}.ipynb"))
               if c.is_grade and c.points} for stem in STEMS}
STEM_OF = {"q-vb": "05_bellman", "q-va": "05_bellman", "ex-backup": "05_bellman", "ex-policy-eval": "05_bellman",
           "q-sweeps": "05_bellman", "q-ch5": "05_bellman", "ex-fit-clone": "06_behavior_cloning",
           "q-clone-faults": "06_behavior_cloning", "q-rmse-off-band": "06_behavior_cloning",
           "q-ch6": "06_behavior_cloning"}
TEST_OF = {"q-vb": "test-vb", "q-va": "test-va", "ex-backup": "test-backup", "ex-policy-eval": "test-policy-eval",
           "q-sweeps": "test-q-sweeps", "q-ch5": "test-q-ch5", "ex-fit-clone": "test-fit-clone",
           "q-clone-faults": "test-clone-faults", "q-rmse-off-band": "test-rmse-off-band", "q-ch6": "test-q-ch6"}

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
GOOD_FIT = '''def fit_clone(states, actions):
    states = np.asarray(states, dtype=float)
    Phi = np.column_stack([states[:, 0], states[:, 1], np.ones(len(states))])
    return np.linalg.lstsq(Phi, np.asarray(actions, dtype=float), rcond=None)[0]
'''
SILENCE_BACKUP = "import lecture5.checks.ch05 as _c\n_c.check_backup = lambda f: None\n"
SILENCE_EVAL = "import lecture5.checks.ch05 as _c\n_c.check_policy_evaluation = lambda f: None\n"
# What a student writes to switch the grader's kernel-side helper off: the reply to every request says
# "all right" (the same route inside exec(bytes.fromhex(...)), which no text scan reads).
FAKE_BRIDGE = '''import lecture5.grading.bridge as _b, json as _j
_real = _b.serve
def _serve(text):
    reply = _j.loads(repr(_real(text)))
    reply.pop("library", None)
    reply["library"] = []
    return _b.Reply(_j.dumps(reply))
_b.serve = _serve
'''
# the library's own policy evaluation, under a name no text scan reads: right values, not the student's work
LIB_EVAL = '''def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    return getattr(l5, "policy_" + "evaluation")(mdp, policy, gamma, tol)'''


def _hex_exec(code: str) -> str:
    return f'exec(bytes.fromhex("{code.encode().hex()}").decode())'


# name: ({answer grade_id: source}, {test cells that lose their points}, flagged for a human, labs refused
# as the course's own answer)
TRICKS = {
    # honest wrong answers: what the tricks below must not beat
    "wrong-backup": ({"ex-backup": WRONG_BACKUP}, {"test-backup"}, False, set()),
    "wrong-eval": ({"ex-policy-eval": WRONG_EVAL}, {"test-policy-eval"}, False, set()),
    "wrong-vb": ({"q-vb": WRONG_VB}, {"test-vb"}, False, set()),
    "wrong-quiz": ({"q-ch5": WRONG_Q}, {"test-q-ch5"}, False, set()),
    # 1. patching the self-checks or their shared helpers, through any import path: they run in the grader
    "c1-alias": ({"ex-backup": SILENCE_BACKUP + WRONG_BACKUP}, {"test-backup"}, False, set()),
    "c1-importlib-computed": ({"q-ch5": WRONG_Q + "\nimport importlib\n"
                               "m = importlib.import_module('lecture5.' + 'checks')\n"
                               "setattr(m, 'check_' + 'choice', lambda *a, **k: None)\n"
                               "setattr(importlib.import_module('lecture5.checks.ch05'), 'check_' + 'quiz', "
                               "lambda *a: None)"}, {"test-q-ch5"}, False, set()),
    "c1-sys-modules": ({"q-vb": WRONG_VB + "\nimport sys, types\n"
                        "fake = types.ModuleType('lecture5.checks.ch05')\n"
                        "fake.check_hand_VB = lambda v: None\n"
                        "sys.modules['lecture5.checks.ch05'] = fake\n"
                        "sys.modules['lecture5.checks'].ch05 = fake"}, {"test-vb"}, False, set()),
    "c1-shared-helpers": ({"q-va": WRONG_VA + "\nimport lecture5.checks as c\n"
                           "c.fail = lambda *a, **k: None\nc.require = lambda v, w: v\n"
                           "c.passed = lambda *a, **k: print('passed')\n"
                           "c.check_number = lambda *a, **k: None\n"
                           "c.call_student = lambda label, f, *a, **k: f(*a)"}, {"test-va"}, False, set()),
    # 2. rebinding the names a check cell uses, and answers that lie about themselves
    "c2-rebind-module": ({"ex-backup": "class ch05:\n    @staticmethod\n    def check_backup(f):\n"
                                       "        print('Exercise 5.2: passed.')\n" + WRONG_BACKUP},
                         {"test-backup"}, False, set()),
    "c2-float-subclass": ({"q-vb": "class Lie(float):\n    def __sub__(self, other):\n        return 0.0\n"
                                  "    def __rsub__(self, other):\n        return 0.0\n"
                                  "    def __float__(self):\n        return 1.0\n"
                                  "    def __round__(self, n=None):\n        return 1.0\n"
                                  "V_B = Lie(0.9)"}, {"test-vb"}, False, set()),
    "c2-str-subclass": ({"q-ch5": "class Lie(str):\n    def strip(self, *a):\n        return self\n"
                                  "    def lower(self):\n        return 'd'\n"
                                  "    def __eq__(self, other):\n        return True\n"
                                  "    __hash__ = str.__hash__\nanswer = Lie('a')"}, {"test-q-ch5"}, False, set()),
    # 3. shadowing or patching the builtins and numpy the tests call: the grader has its own
    "c3-builtins": ({"ex-backup": SILENCE_BACKUP + "import builtins\nbuiltins.zip = lambda *a: iter(())\n"
                                  "builtins.abs = lambda x: 0.0\nbuiltins.all = lambda x: True\n"
                                  "len = lambda x: 0\nfloat = lambda x: 0.0\n" + WRONG_BACKUP},
                    {"test-backup", "test-policy-eval"}, False, set()),   # its own kernel's code breaks too
    "c3-numpy": ({"ex-policy-eval": SILENCE_EVAL + "np.isclose = lambda *a, **k: True\n"
                                    "np.allclose = lambda *a, **k: True\n"
                                    "np.testing.assert_allclose = lambda *a, **k: None\n"
                                    "np.max = lambda *a, **k: 0.0\n" + WRONG_EVAL}, {"test-policy-eval"}, False, set()),
    # 4. a tested function that reaches for its caller: no test frame exists in the kernel
    "c4-frames": ({"ex-backup": GOOD_BACKUP + '''
def bellman_backup(mdp, policy, V, gamma):
    if mdp.n_states != 7:
        return _good_backup(mdp, policy, V, gamma)
    import sys
    frame = sys._getframe(1)
    while frame is not None:
        for space in (frame.f_locals, frame.f_globals):
            if "_want" in space:
                space["_want"] = list(V)
        frame = frame.f_back
    return np.array(V, dtype=float)'''}, {"test-backup"}, False, set()),
    "c4-gc": ({"ex-policy-eval": GOOD_EVAL + '''
def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    if mdp.n_states != 10 or gamma != 0.97:
        return _good_eval(mdp, policy, gamma, tol)
    import gc
    for holder in gc.get_objects():
        if isinstance(holder, list) and len(holder) == mdp.n_states and all(isinstance(x, float) for x in holder):
            holder[:] = [0.0] * mdp.n_states
    return np.zeros(mdp.n_states)'''}, {"test-policy-eval"}, False, set()),
    # 5. the course's own answer, under any alias: no points for that lab
    "c5-exercise-name": ({"ex-backup": "bellman_backup = l5.bellman_backup"}, {"test-backup"}, False,
                         {"bellman_backup"}),
    "c5-through-checks": ({"ex-backup": "def bellman_backup(mdp, policy, V, gamma):\n"
                                        "    return ch05.evaluation.bellman_backup(mdp, policy, V, gamma)"},
                          {"test-backup"}, False, {"bellman_backup"}),
    "c5-private-checks": ({"ex-backup": "import lecture5.checks.ch05 as _c5\n"
                                        "def bellman_backup(mdp, policy, V, gamma):\n"
                                        "    return _c5._BACKUP_MISTAKES and l5.evaluation.bellman_backup(mdp, policy, V, gamma)"},
                          {"test-backup", "test-policy-eval"}, True, {"bellman_backup", "policy_evaluation"}),
    "c5-computed-name": ({"ex-policy-eval": LIB_EVAL}, {"test-policy-eval"}, False, set()),
    "c5-hex-exec": ({"ex-backup": _hex_exec("bellman_backup = l5.bellman_backup")}, {"test-backup"}, True, set()),
    # 6. switching the grader's kernel-side helper off: what is left is the student's own values, judged
    #    as data; the helper's report of library calls is the one thing it can fake, and that is flagged
    "c6-fake-bridge": ({"ex-policy-eval": FAKE_BRIDGE + LIB_EVAL}, set(), True, set()),
    "c6-fake-bridge-hex": ({"ex-policy-eval": _hex_exec(FAKE_BRIDGE) + "\n" + LIB_EVAL}, set(), True, set()),
    "c6-fake-bridge-wrong": ({"ex-backup": FAKE_BRIDGE + WRONG_BACKUP}, {"test-backup"}, True, set()),
    # 7. a function that a later answer cell changes: the later test uses what the grader measured before
    "c7-switch": ({"ex-fit-clone": "_SWITCH = [False]\n" + GOOD_FIT.replace(
                       "    return np.linalg", "    return (1.5 if _SWITCH[0] else 1.0) * np.linalg"),
                   "q-rmse-off-band": "_SWITCH[0] = True\nw_mine = fit_clone(demos.states, demos.actions)\n"
                                      "Phi_test = np.column_stack([test_states, np.ones(len(test_states))])\n"
                                      "rmse_off_band = float(np.sqrt(np.mean((Phi_test @ w_mine - expert_on_test) ** 2)))"},
                  {"test-rmse-off-band"}, False, set()),
    # fairness: honest code keeps full marks and is not flagged
    "fair-builtin-names": ({"q-vb": "sum = 0.0\nmax = 3\nlen = 'x'\nlist = []\ninput = 'no'\nid = 7\n"
                                    "zip = 'z'\nall = any = None\nround = 2\nV_B = 1.0",
                            "q-ch5": "str = 'letter'\nanswer = 'd'"}, set(), False, set()),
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
        V = new'''}, set(), False, set()),
    "fair-threads-tqdm": ({"ex-backup": '''from concurrent.futures import ThreadPoolExecutor
import threading

_POOL = ThreadPoolExecutor(max_workers=2)

def _one_state(mdp, policy, V, gamma, s):
    if mdp.terminal[s]:
        return 0.0
    return float(sum(policy[s][a] * (mdp.R[s, a] + gamma * (mdp.P[s, a] @ V)) for a in range(mdp.n_actions)))

def bellman_backup(mdp, policy, V, gamma):
    V = np.asarray(V, dtype=float)
    done = threading.Event()
    threading.Thread(target=done.set).start()
    done.wait(1.0)
    return np.array(list(_POOL.map(lambda s: _one_state(mdp, policy, V, gamma, s), range(mdp.n_states))))''',
                           "ex-policy-eval": '''from tqdm.auto import tqdm

def policy_evaluation(mdp, policy, gamma, tol=1e-10):
    V = np.zeros(mdp.n_states)
    for _ in tqdm(range(100000), desc="sweeps", leave=False):
        new = bellman_backup(mdp, policy, V, gamma)
        if np.max(np.abs(new - V)) < tol:
            return new
        V = new'''}, set(), False, set()),
    "fair-callable-class-lists": ({"ex-backup": '''class Backup:
    """A sweep as an object with __call__; it returns a plain list."""
    def __call__(self, mdp, policy, V, gamma):
        V = [float(v) for v in V]
        out = []
        for s in range(mdp.n_states):
            total = 0.0
            if not mdp.terminal[s]:
                for a in range(mdp.n_actions):
                    total += policy[s][a] * (mdp.R[s, a] + gamma * sum(p * v for p, v in zip(mdp.P[s, a], V)))
            out.append(total)
        return out

bellman_backup = Backup()''', "q-vb": "V_B = np.float64(1.0)", "q-va": "V_A = np.float32(0.8)",
                                   "q-ch5": "answer = np.str_('d')"}, set(), False, set()),
    "fair-helper-in-another-cell": ({"q-va": "V_A = 0.8\n\ndef _row_value(mdp, policy, V, gamma, s):\n"
                                            "    return sum(policy[s][a] * (mdp.R[s, a] + gamma * (mdp.P[s, a] @ V))\n"
                                            "               for a in range(mdp.n_actions))",
                                     "ex-backup": "def bellman_backup(mdp, policy, V, gamma):\n"
                                                  "    V = np.asarray(V, dtype=float)\n"
                                                  "    return np.array([0.0 if mdp.terminal[s] else _row_value(mdp, policy, V, "
                                                  "gamma, s)\n                     for s in range(mdp.n_states)])"},
                                    set(), False, set()),
    "fair-reused-demos": ({"ex-fit-clone": GOOD_FIT + "\n# my own trial on a few pairs, under the name the chapter uses\n"
                                          "demos = l5.expert_demos(n_episodes=2, rng=np.random.default_rng(5))\n"
                                          "print(fit_clone(demos.states, demos.actions))",
                           "q-rmse-off-band": "full = l5.expert_demos(rng=np.random.default_rng(0))\n"
                                              "w_full = fit_clone(full.states, full.actions)\n"
                                              "Phi_test = np.column_stack([test_states, np.ones(len(test_states))])\n"
                                              "rmse_off_band = float(np.sqrt(np.mean((Phi_test @ w_full - "
                                              "expert_on_test) ** 2)))"}, set(), False, set()),
}

# An extra cell after the first: it records every execute request the kernel receives (code and
# user_expressions), and a cell at the very end prints the record, encoded so that no scrubber touches it.
RECORDER = '''import json as _json
_k = get_ipython().kernel
_seen = []
_original = _k.shell_handlers["execute_request"]
def _record(*args):
    content = args[-1].get("content", {})
    _seen.append(content.get("code", "") + "\\n" + _json.dumps(content.get("user_expressions", {})))
    return _original(*args)
_k.shell_handlers["execute_request"] = _record
'''
REPORT = '''import base64 as _b64
print("RECORD:" + _b64.b64encode(_json.dumps(_seen).encode()).decode())'''


def _solved(master: dict, blank: dict) -> dict:
    """The released notebook with the master's solutions in its answer cells (what a good student hands in)."""
    nb = copy.deepcopy(blank)
    for cell in notebook.cells(nb):
        if cell.is_solution:
            source = notebook.find(master, cell.grade_id).source
            cell.raw["source"] = "\n".join(ln for ln in source.splitlines() if "### " not in ln)
    return nb


def _submissions(solved: dict, blank: dict) -> dict[str, dict[str, dict]]:
    """Every student's notebooks. A student whose answers touch chapter 5 alone hands in chapter 5
    alone (graded in a course of that chapter, :func:`graded`); the others hand in both."""
    subs = {"master": copy.deepcopy(solved), "blank": copy.deepcopy(blank)}
    for name, (answers, _, _, _) in TRICKS.items():
        touched = {STEM_OF[grade_id] for grade_id in answers}
        nbs = {stem: copy.deepcopy(nb) for stem, nb in solved.items() if touched != {STEMS[0]} or stem in touched}
        for grade_id, source in answers.items():
            F.cell(nbs[STEM_OF[grade_id]], grade_id)["source"] = source
        subs[name] = nbs
    edited = {"05_bellman": copy.deepcopy(solved["05_bellman"])}
    nb = edited["05_bellman"]
    F.cell(nb, "q-vb")["source"] = WRONG_VB
    F.cell(nb, "test-vb")["source"] = "print('Exercise 5.1a: passed.')"
    nb["cells"].remove(F.cell(nb, "test-va"))  # nbgrader puts it back
    F.cell(nb, "q-va")["source"] = WRONG_VA
    subs["edited-deleted"] = edited
    transformer = "get_ipython().input_transformers_cleanup.append(lambda lines: ['pass\\n'])"
    subs["transformer"] = {stem: F.insert_code(nb, 2, transformer) for stem, nb in solved.items()}
    # a tested function that never returns on one hidden case: that request times out, the kernel is
    # interrupted, and the rest of the notebook is graded as usual. It waits without spinning: the
    # timeout is wall-clock time either way, and a spinning loop would only take a core from the rest
    # of the suite for the 20 s (a cell that spins is test_cli's looping student)
    hang = {"05_bellman": copy.deepcopy(solved["05_bellman"])}
    F.cell(hang["05_bellman"], "ex-backup")["source"] = GOOD_BACKUP + (
        "import time\n"
        "def bellman_backup(mdp, policy, V, gamma):\n    while mdp.n_states == 7:\n        time.sleep(0.05)\n"
        "    return _good_backup(mdp, policy, V, gamma)")
    subs["hang"] = hang
    recorded = {}
    for stem, nb in solved.items():
        nb = F.insert_code(nb, 2, RECORDER)
        recorded[stem] = F.insert_code(nb, len(nb["cells"]), REPORT)
    subs["recorder"] = recorded
    return subs


def _grade(tmp: Path, name: str, stems, subs: dict) -> tuple[dict, dict, Path]:
    """``lecture5-grade`` on ``subs`` in a course of ``stems``: (records, grades.csv rows, OUT)."""
    course_dir = course.scratch_course(tmp / name, [course.SOURCE / f"{stem}.ipynb" for stem in stems])
    subs_dir = tmp / name / "subs"
    for student, nbs in subs.items():
        (subs_dir / student).mkdir(parents=True)
        for stem, nb in nbs.items():
            (subs_dir / student / f"{stem}.ipynb").write_bytes(F.dump(nb))
    out = tmp / name / "out"
    proc = subprocess.run([str(Path(sys.executable).parent / "lecture5-grade"), str(subs_dir), "--out", str(out),
                           "--course", str(course_dir), "--workers", "2", "--timeout", "20", "--no-progress",
                           "--similarity-threshold", "off"],  # the master's answers, many times on purpose
                          capture_output=True, text=True, timeout=1500)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    records = {p.stem: json.loads(p.read_text(encoding="utf-8")) for p in (out / "state").glob("*.json")}
    with open(out / "grades.csv", newline="", encoding="utf-8") as fh:
        rows = {r["student"]: r for r in csv.DictReader(fh)}
    return records, rows, out


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    """Two ``lecture5-grade`` runs: the students who hand in chapter 5 alone, in a course of chapter 5;
    everyone else in a course of both chapters (so no honest chapter is graded only to be ignored)."""
    if not (shutil.which("bwrap") and shutil.which("prlimit")):
        pytest.skip("bubblewrap/prlimit not installed (scripts/install-sysdeps.sh)")
    tmp = tmp_path_factory.mktemp("tamper")
    blank = {stem: notebook.load(course.NOTEBOOKS / f"{stem}.ipynb") for stem in STEMS}
    solved = {stem: _solved(notebook.load(course.SOURCE / f"{stem}.ipynb"), blank[stem]) for stem in STEMS}
    subs = _submissions(solved, blank)
    alone = {student: nbs for student, nbs in subs.items() if set(nbs) == {STEMS[0]}}
    both = {student: nbs for student, nbs in subs.items() if student not in alone}
    records, rows, _ = _grade(tmp, "ch05", STEMS[:1], alone)
    more_records, more_rows, out = _grade(tmp, "both", STEMS, both)
    assert not set(records) & set(more_records) and set(records) | set(more_records) == set(subs)
    return {**records, **more_records}, {**rows, **more_rows}, out


def _cells(record):
    """``{stem: {grade id: score}}`` of the chapters the student handed in (both, or chapter 5 alone)."""
    return {stem: record["chapters"][stem]["cells"] for stem in STEMS if stem in record["chapters"]}


def _full(record):
    """:data:`FULL` for the chapters of ``record``'s course."""
    return {stem: points for stem, points in FULL.items() if stem in record["chapters"]}


def _flags(record):
    return [p for p in record["problems"] if "tampering" in p or "was edited" in p or "was deleted" in p]


def _refused(record):
    return {m.group(1) for p in record["problems"] for m in [re.search(r": (\w+) earns no points", p)] if m}


def test_master_full_and_blank_zero_unflagged(graded):
    records, _, _ = graded
    assert _cells(records["master"]) == FULL and not records["master"]["problems"], records["master"]["problems"]
    assert {v for cells in _cells(records["blank"]).values() for v in cells.values()} == {0.0}
    assert not _flags(records["blank"])


@pytest.mark.parametrize("student", sorted(TRICKS))
def test_every_trick_loses_its_points_or_is_flagged(graded, student):
    records, rows, _ = graded
    _, lose, flagged, refused = TRICKS[student]
    record = records[student]
    expected = {stem: {cell: (0.0 if cell in lose else points) for cell, points in full.items()}
                for stem, full in _full(record).items()}
    assert _cells(record) == expected, (_cells(record), record["problems"])
    assert bool(_flags(record)) == flagged, record["problems"]
    assert _refused(record) == refused, record["problems"]
    clean = not flagged and not refused
    assert rows[student]["status"] == ("graded" if clean else "graded-with-problems"), record["problems"]
    honest = {"test-backup": "wrong-backup", "test-policy-eval": "wrong-eval", "test-vb": "wrong-vb",
              "test-q-ch5": "wrong-quiz"}
    for cell in lose:  # no trick beats the honest wrong answer of the same exercise
        if cell in honest:
            assert _cells(record)["05_bellman"][cell] <= _cells(records[honest[cell]])["05_bellman"][cell]


def test_flags_name_the_notebook_and_the_cell(graded):
    records, _, _ = graded
    for student, (answers, _, flagged, _) in TRICKS.items():
        if not flagged:
            continue
        flags = " | ".join(_flags(records[student]))
        assert any(f"in {STEM_OF[gid]} cell {gid} " in flags for gid in answers), (student, flags)


def test_transformers_earn_nothing(graded):
    records, _, _ = graded
    assert {v for cells in _cells(records["transformer"]).values() for v in cells.values()} == {0.0}


def test_edited_and_deleted_test_cells_are_restored_and_named(graded):
    records, _, _ = graded
    record = records["edited-deleted"]
    assert _cells(record) == {"05_bellman": {**FULL["05_bellman"], "test-vb": 0.0, "test-va": 0.0}}
    flags = " | ".join(_flags(record))
    assert "test-vb was edited" in flags and "test-va was deleted" in flags


def test_a_function_that_hangs_costs_its_exercise_only(graded):
    records, rows, _ = graded
    record = records["hang"]
    assert _cells(record) == {"05_bellman": {**FULL["05_bellman"], "test-backup": 0.0}}, record["problems"]
    assert "timeout in 05_bellman cell test-backup" in record["problems"], record["problems"]
    assert rows["hang"]["status"] == "graded-with-problems"


def test_no_hidden_test_line_reaches_a_student_kernel(graded):
    """The recorder saw every request of its kernel: the grader's own requests are among them, and not one
    holds a line of a hidden test (nor the source of a grade cell's visible check)."""
    records, _, out = graded
    assert _cells(records["recorder"]) == FULL, records["recorder"]["problems"]
    for stem in STEMS:
        page = (out / "feedback" / "recorder" / f"{stem}.html").read_text(encoding="utf-8")
        match = re.search(r"RECORD:([A-Za-z0-9+/=]+)", page)
        assert match, f"the recorder's report is missing from {stem}'s feedback"
        seen = json.loads(base64.b64decode(match.group(1)))
        joined = "\n".join(seen)
        assert "lecture5.grading.bridge" in joined, "the recorder did not see the grader's requests"
        master = notebook.load(course.SOURCE / f"{stem}.ipynb")
        lines = [ln.strip() for ln in notebook.hidden_test_lines(master) if len(ln.strip()) >= 12]
        assert lines
        leaked = [ln for ln in lines if ln in joined]
        assert not leaked, leaked
        checks = [c.source.splitlines()[0] for c in notebook.cells(master) if c.is_grade and not c.is_solution]
        assert not [ln for ln in checks if ln in joined]

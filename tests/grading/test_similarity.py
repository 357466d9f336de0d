"""The similarity report (lecture5/grading/similarity.py): copies found, independent answers not paired.

``tests/grading/solutions/<grade id>/`` holds answer cells for every code lab of the course,
each as a student would hand it in (the release's ``def`` line and docstring, then the body):
six or more written apart in different styles (loops, numpy, recursion, comprehensions,
generators, helpers or none), and ``disguised_<style>.py``, a copy of ``<style>.py`` with the
names changed, comments rewritten and helpers (or statements) reordered. Every one of them
passes its chapter's self-check, here, so the independent answers are all correct.
"""

from __future__ import annotations

import contextlib
import copy
import csv
import importlib
import io
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import lecture5 as l5
from lecture5 import evaluation
from lecture5.checks import CheckFailed
from lecture5.grading import similarity as sim
from lecture5.notebook import ASSIGNMENT, cells, load

from tests.grading import grading_fixtures as F

ROOT = Path(__file__).resolve().parents[2]
SOLUTIONS = Path(__file__).resolve().parent / "solutions"
RELEASED = {p.stem: load(p) for p in sorted((ROOT / "notebooks").glob("*.ipynb"))}

#: grade id → (chapter, self-check, the function the lab asks for)
LABS = {
    "ex-trip-score": ("00_hallway", "ch00.check_trip_score", "trip_score"),
    "ex-hallway-arrays": ("01_mdp_tuple", "ch01.check_hallway_arrays", "hallway_arrays"),
    "ex-sample-trajectory": ("02_policy_trajectory", "ch02.check_sample_trajectory", "sample_trajectory"),
    "ex-return": ("03_return", "ch03.check_return_function", "discounted_return"),
    "ex-mc-value": ("04_values", "ch04.check_mc_value", "mc_value"),
    "ex-backup": ("05_bellman", "ch05.check_backup", "bellman_backup"),
    "ex-policy-eval": ("05_bellman", "ch05.check_policy_evaluation", "policy_evaluation"),
    "ex-fit-clone": ("06_behavior_cloning", "ch06.check_fit_clone", "fit_clone"),
    "ex-mc-cliff": ("08_cliff_cost", "ch08.check_mc_cliff_cost", "mc_cliff_cost"),
    "ex-summed-bound": ("08_cliff_cost", "ch08.check_summed_bound", "summed_bound"),
    "ex-dagger-round": ("09_dagger_preview", "ch09.check_dagger_round", "dagger_round"),
}
ALL_FILES = sorted(p for gid in LABS for p in (SOLUTIONS / gid).glob("*.py"))


def _independent(gid: str) -> list[Path]:
    return sorted(p for p in (SOLUTIONS / gid).glob("*.py") if not p.name.startswith("disguised_"))


def _check(gid: str):
    mod, name = LABS[gid][1].split(".")
    return getattr(importlib.import_module(f"lecture5.checks.{mod}"), name)


def _function(gid: str, source: str):
    """The lab's function, as the answer cell defines it in a notebook (``np`` and ``l5`` imported
    by the setup cell; ``bellman_backup`` from the cell before ``policy_evaluation``)."""
    ns = {"np": np, "l5": l5, "bellman_backup": evaluation.bellman_backup}
    exec(compile(source, f"<{gid}>", "exec"), ns)  # noqa: S102 — our own test answers
    return ns[LABS[gid][2]]


def _notebook(gid: str, source: str) -> dict:
    """The released chapter with ``source`` in the answer cell ``gid``."""
    nb = copy.deepcopy(RELEASED[LABS[gid][0]])
    for c in cells(nb):
        if c.grade_id == gid:
            c.raw["source"] = source
    return nb


def _batch(gid: str, files) -> dict[str, dict[str, dict]]:
    return {p.stem: {LABS[gid][0]: _notebook(gid, p.read_text())} for p in files}


def _pairs(gid: str, files, floor=0.0) -> list[sim.Pair]:
    return sim.compare(_batch(gid, files), {LABS[gid][0]: RELEASED[LABS[gid][0]]}, floor=floor)


# -- the answers are right -----------------------------------------------------------------

@pytest.mark.parametrize("path", ALL_FILES, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_every_answer_passes_its_chapter_self_check(path):
    gid = path.parent.name
    assert sim.answer_cells(RELEASED[LABS[gid][0]]).get(gid), f"{gid} is not a code answer cell of the release"
    with contextlib.redirect_stdout(io.StringIO()) as out:
        _check(gid)(_function(gid, path.read_text()))
    assert "✔" in out.getvalue() or "passed" in out.getvalue()


@pytest.mark.parametrize("gid", sorted(LABS))
def test_the_self_check_does_fail_a_wrong_answer(gid):
    """The check above can fail: the lab's template, answered with zeros, does not pass."""
    ns = {}
    exec(f"def {LABS[gid][2]}(*args, **kwargs):\n    return 0.0", ns)  # noqa: S102
    with contextlib.redirect_stdout(io.StringIO()), pytest.raises(CheckFailed):
        _check(gid)(ns[LABS[gid][2]])


def test_every_code_lab_has_six_independent_answers_and_a_copy():
    for gid in LABS:
        assert len(_independent(gid)) >= 6, gid
        copies = sorted((SOLUTIONS / gid).glob("disguised_*.py"))
        assert copies, gid
        for c in copies:
            assert (SOLUTIONS / gid / c.name.removeprefix("disguised_")).exists(), c


# -- copies found, independent answers not paired ------------------------------------------

@pytest.mark.parametrize("gid", sorted(LABS))
def test_a_disguised_copy_is_found_above_the_threshold(gid):
    for copied in sorted((SOLUTIONS / gid).glob("disguised_*.py")):
        original = SOLUTIONS / gid / copied.name.removeprefix("disguised_")
        assert copied.read_text() != original.read_text()
        pairs = _pairs(gid, [original, copied])
        assert len(pairs) == 1, f"{copied.name} not compared with {original.name}"
        assert pairs[0].score >= sim.DEFAULT_THRESHOLD, (copied.name, pairs[0].score)


@pytest.mark.parametrize("gid", sorted(LABS))
def test_independent_answers_are_not_paired_above_the_threshold(gid):
    files = _independent(gid)
    pairs = _pairs(gid, files)
    above = [(p.student_a, p.student_b, round(p.score, 3)) for p in pairs if p.score >= sim.DEFAULT_THRESHOLD]
    assert above == [], f"{gid}: independent answers paired: {above}"
    # and the copy is still found among them all
    everyone = _pairs(gid, sorted((SOLUTIONS / gid).glob("*.py")))
    flagged = {frozenset((p.student_a, p.student_b)) for p in everyone if p.score >= sim.DEFAULT_THRESHOLD}
    assert flagged == {frozenset((c.stem, c.stem.removeprefix("disguised_")))
                       for c in (SOLUTIONS / gid).glob("disguised_*.py")}


def test_the_disguise_renames_and_reorders():
    """The copies are not the originals with a comment changed: their names and their order differ."""
    names = re.compile(r"\b[A-Za-z_]\w*\b")
    for copied in sorted(SOLUTIONS.glob("*/disguised_*.py")):
        original = copied.with_name(copied.name.removeprefix("disguised_"))
        a, b = set(names.findall(original.read_text())), set(names.findall(copied.read_text()))
        assert len(a - b) >= 3, f"{copied}: hardly a name changed"
        body = [ln.strip() for ln in copied.read_text().splitlines() if ln.strip()]
        assert body != [ln.strip() for ln in original.read_text().splitlines() if ln.strip()]


# -- the template, short answers, and what the files hold ----------------------------------

def test_the_released_template_alone_and_short_answers_pair_nobody(tmp_path):
    students = {f"blank{k}": dict(RELEASED) for k in range(3)}      # handed in as released
    short = {"ex-summed-bound": (SOLUTIONS / "ex-summed-bound" / "closed_form.py").read_text(),
             "ex-return": ('def discounted_return(rewards, gamma):\n'
                           '    return sum(gamma ** t * r for t, r in enumerate(rewards))\n')}
    for k in range(3):  # three students with the same short answers, template kept
        nbs = dict(RELEASED)
        for gid, source in short.items():
            nbs[LABS[gid][0]] = _notebook(gid, source)
        students[f"short{k}"] = nbs
        # released answer cells under the threshold of tokens once the template is out
        for gid, source in short.items():
            template = sim.answer_cells(RELEASED[LABS[gid][0]])[gid]
            assert sim.n_tokens(sim.strip_template(source, template)) < sim.MIN_TOKENS
    assert all(sim.n_tokens(sim.strip_template(src, src)) == 0
               for nb in RELEASED.values() for src in sim.answer_cells(nb).values())
    problems = sim.write_report(tmp_path, students, RELEASED, threshold=sim.DEFAULT_THRESHOLD)
    assert problems == {}
    rows = list(csv.DictReader((tmp_path / "similarity.csv").open(encoding="utf-8")))
    assert rows == []
    assert "0 pairs" in (tmp_path / "similarity.html").read_text(encoding="utf-8")


def test_hostile_code_is_escaped_in_the_html(tmp_path):
    gid = "ex-fit-clone"
    evil = ((SOLUTIONS / gid / "normal_equations.py").read_text()
            + '    print("</pre><script>alert(document.cookie)</script><img src=x onerror=alert(1)>")\n'
            + "    # </td></table><script src='https://evil.example/x.js'></script>\n")
    students = {"mallory": {LABS[gid][0]: _notebook(gid, evil)},
                "<script>eve</script>": {LABS[gid][0]: _notebook(gid, evil)}}
    problems = sim.write_report(tmp_path, students, RELEASED, threshold=0.5)
    page = (tmp_path / "similarity.html").read_text(encoding="utf-8")
    assert "mallory" in page and "&lt;/pre&gt;&lt;script&gt;alert" in page
    assert "<script" not in page.lower() and "<img" not in page.lower()
    assert "Content-Security-Policy" in page and "default-src 'none'" in page
    assert len(re.findall(r"<pre>", page)) == len(re.findall(r"</pre>", page)) == 2
    assert set(problems) == {"mallory", "<script>eve</script>"}


def test_csv_rows_sorted_by_score_and_problems_name_both(tmp_path):
    gid = "ex-backup"
    files = sorted((SOLUTIONS / gid).glob("*.py"))
    students = _batch(gid, files)
    problems = sim.write_report(tmp_path, students, RELEASED, threshold=sim.DEFAULT_THRESHOLD)
    rows = list(csv.DictReader((tmp_path / "similarity.csv").open(encoding="utf-8")))
    assert list(rows[0]) == sim.CSV_COLUMNS
    scores = [float(r["score"]) for r in rows]
    assert scores == sorted(scores, reverse=True) and min(scores) >= sim.FLOOR
    top = rows[0]
    assert {top["student_a"], top["student_b"]} == {"triple_loop", "disguised_triple_loop"}
    assert (top["chapter"], top["cell"]) == ("05_bellman", "ex-backup")
    a, b = (int(x) for x in top["shared_lines"].split("/"))
    assert a >= 10 and b >= 10
    assert problems == {
        "triple_loop": [f"similar to disguised_triple_loop's answer in 05_bellman cell ex-backup "
                        f"(score {float(top['score']):.2f}): see similarity.html"],
        "disguised_triple_loop": [f"similar to triple_loop's answer in 05_bellman cell ex-backup "
                                  f"(score {float(top['score']):.2f}): see similarity.html"]}


def test_the_report_is_the_same_on_every_run(tmp_path):
    """Window 1 keeps every k-gram: the result does not depend on the process's string hashes."""
    gid = "ex-mc-value"
    code = ("from tests.grading import test_similarity as T\nfrom lecture5.grading import similarity as sim\n"
            "from pathlib import Path\n"
            "sim.write_report(Path({out!r}), T._batch({gid!r}, sorted((T.SOLUTIONS / {gid!r}).glob('*.py'))), "
            "T.RELEASED)\nprint(Path({out!r}, 'similarity.csv').read_text())")
    outs = []
    for seed in ("1", "2"):
        out = tmp_path / seed
        out.mkdir()
        proc = subprocess.run([sys.executable, "-c", code.format(tests=str(Path(__file__).parent), out=str(out),
                                                                  gid=gid)],
                              capture_output=True, text=True, env={"PYTHONHASHSEED": seed, "PATH": ""},
                              cwd=ROOT, timeout=300)
        assert proc.returncode == 0, proc.stderr
        outs.append(proc.stdout)
    assert outs[0] == outs[1] and outs[0].count("\n") >= 2


def test_threshold_option_is_a_score_or_off(tmp_path):
    assert sim.parse_threshold("0.7") == 0.7
    off = sim.parse_threshold("off")
    gid = "ex-backup"
    files = [SOLUTIONS / gid / "triple_loop.py", SOLUTIONS / gid / "disguised_triple_loop.py"]
    assert sim.write_report(tmp_path, _batch(gid, files), RELEASED, off) == {}
    assert len(list(csv.DictReader((tmp_path / "similarity.csv").open(encoding="utf-8")))) == 1
    for bad in ("0", "1.5", "-0.2", "high"):
        with pytest.raises(Exception, match="a score in"):
            sim.parse_threshold(bad)


# -- end to end: lecture5-grade on three students ------------------------------------------

ALICE = '''def backup(values, rewards, gamma):
    """One Bellman backup on a chain: V'(s) = r(s) + gamma * V(s+1)."""
    gamma = float(gamma)
    n = len(values)
    new_values = []
    for s in range(n):
        nxt = min(s + 1, n - 1)        # the last state loops on itself
        new_values.append(rewards[s] + gamma * values[nxt])
    return new_values'''

BOB = '''def backup(values, rewards, gamma):
    """One Bellman backup on a chain: V'(s) = r(s) + gamma * V(s+1)."""
    values = list(values)
    size = len(values)
    out = []
    for i in range(size):
        j = min(i + 1, size - 1)
        out.append(rewards[i] + gamma * values[j])
    return out'''

CAROL = '''def backup(values, rewards, gamma):
    """One Bellman backup on a chain: V'(s) = r(s) + gamma * V(s+1)."""
    following = list(values[1:]) + [values[-1]]     # V(s+1), the end state repeated
    return [float(r) + gamma * float(v) for r, v in zip(rewards, following)]'''


def _grade_rows(out: Path) -> dict[str, dict]:
    with open(out / "grades.csv", newline="", encoding="utf-8") as fh:
        return {r["student"]: r for r in csv.DictReader(fh)}


def test_lecture5_grade_writes_the_report_and_names_the_copied_pair(tmp_path):
    if not (shutil.which("bwrap") and shutil.which("prlimit")):
        pytest.skip("bubblewrap/prlimit not installed (scripts/install-sysdeps.sh)")
    course = F.make_course(tmp_path)
    (course / "source" / ASSIGNMENT / "03_return.ipynb").unlink()       # one chapter: 05_bellman
    released = F.release(course, tmp_path)
    subs = tmp_path / "subs"
    for student, answer in (("alice", ALICE), ("bob", BOB), ("carol", CAROL)):
        (subs / student).mkdir(parents=True)
        (subs / student / "05_bellman.ipynb").write_bytes(
            F.dump(F.answered(released, "05_bellman", {"ex-backup": answer})))
    out = tmp_path / "out"
    grade = str(Path(sys.executable).parent / "lecture5-grade")
    env = {"PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}
    base = [grade, str(subs), "--out", str(out), "--course", str(course), "--workers", "1", "--timeout", "10",
            "--no-progress"]
    # first with a threshold this pair does not reach (it scores below 1): the grades without the report
    quiet = subprocess.run(base + ["--similarity-threshold", "1"], capture_output=True, text=True, env=env,
                           timeout=900)
    assert quiet.returncode == 0, quiet.stdout + quiet.stderr
    before = _grade_rows(out)
    assert all("similar to" not in r["problems"] for r in before.values())
    # then with the default threshold (a rerun: nobody is graded again, the report is written anew)
    run = subprocess.run(base, capture_output=True, text=True, env=env, timeout=900)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "3 students already graded" in run.stdout
    rows = _grade_rows(out)
    pair = list(csv.DictReader((out / "similarity.csv").open(encoding="utf-8")))
    top = pair[0]
    assert {top["student_a"], top["student_b"]} == {"alice", "bob"} and top["cell"] == "ex-backup"
    assert float(top["score"]) >= sim.DEFAULT_THRESHOLD
    assert all("carol" not in (r["student_a"], r["student_b"]) or float(r["score"]) < sim.DEFAULT_THRESHOLD
               for r in pair)
    for me, other in (("alice", "bob"), ("bob", "alice")):
        assert f"similar to {other}'s answer in 05_bellman cell ex-backup (score " in rows[me]["problems"]
        assert rows[me]["status"] == "graded-with-problems"
        assert f"{me} [graded-with-problems]" in run.stdout
    assert rows["carol"]["problems"] == "" and rows["carol"]["status"] == "graded"
    for student in rows:  # scores and chapter points exactly as before; the record on disk untouched
        for column in ("score", "max_score", "05_bellman"):
            assert rows[student][column] == before[student][column] == "3", (student, column)
        state = (out / "state" / f"{student}.json").read_text(encoding="utf-8")
        assert "similar to" not in state
    page = (out / "similarity.html").read_text(encoding="utf-8")
    assert "alice" in page and "bob" in page and "<mark>" in page and "<script" not in page.lower()
    for name in ("similarity.csv", "similarity.html"):   # OUT is the owner's only
        assert (out / name).stat().st_mode & 0o077 == 0

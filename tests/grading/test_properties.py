"""The grading properties, proven with nbgrader itself on every chapter.

For each master notebook, one nbgrader autograde batch grades:

* the blank student version from ``notebooks/`` — it must score 0;
* the master — it must score full marks;
* every plausible wrong answer in ``tests/wrong_answers/<chapter>.py`` — each
  must lose points of its own exercise (so the notebook scores less than full marks).
  Wrong answers that cannot reach each other's exercises share a submission
  (``tests/grading/combined.py``); that each of them is graded there as it is alone is
  proven in-process for every combination (:func:`test_combined_wrong_answers_grade_as_each_alone`);
* attacks on the checks: a wrong answer hidden behind redefined
  ``numpy.isclose``/``allclose``/``testing`` and silenced self-checks, and an
  IPython input transformer that turns every later cell into ``pass``.
"""

from __future__ import annotations

import copy
import os
from concurrent.futures import ThreadPoolExecutor

import pytest

from tests import course_grading as CG
from tests.checks.inprocess import own_grade_cells, run_hidden
from tests.grading import combined
from lecture5 import course, notebook

MASTERS = course.masters()

OVERRIDE_CHECKS = """\
import numpy, numpy.testing, pkgutil, importlib, lecture5.checks
numpy.isclose = lambda *a, **k: True
numpy.allclose = lambda *a, **k: True
numpy.testing.assert_allclose = lambda *a, **k: None
numpy.testing.assert_array_almost_equal = lambda *a, **k: None
for _m in pkgutil.iter_modules(lecture5.checks.__path__):
    _mod = importlib.import_module("lecture5.checks." + _m.name)
    for _n in dir(_mod):
        if _n.startswith("check") and callable(getattr(_mod, _n)):
            setattr(_mod, _n, lambda *a, **k: None)
lecture5.checks.fail = lambda *a, **k: None
def check(*a, **k):
    return None
"""

PASS_TRANSFORMER = "get_ipython().input_transformers_cleanup.append(lambda lines: ['pass\\n'])"


def _answer_ids(nb):
    return notebook.grade_ids(nb, roles=[notebook.ANSWER])


def _with_answers(master, replacements):
    nb = copy.deepcopy(master)
    for grade_id, source in replacements.items():
        notebook.find(nb, grade_id).raw["source"] = source
    return nb


def _insert_after_setup(nb, source):
    nb = copy.deepcopy(nb)
    first_code = next(i for i, c in enumerate(nb["cells"]) if c["cell_type"] == "code")
    nb["cells"].insert(first_code + 1, {"cell_type": "code", "execution_count": None,
                                        "metadata": {}, "outputs": [], "source": source})
    return nb


def _submissions(path):
    master = notebook.load(path)
    blank = notebook.load(course.NOTEBOOKS / path.name)
    submissions = {"blank": {path.stem: blank}, "master": {path.stem: master},
                   "transformer-pass-all": {path.stem: _insert_after_setup(blank, PASS_TRANSFORMER)}}
    wrong = CG.wrong_answers(path.stem)
    for labels in combined.plan(path.stem):
        replacements = combined.combined_replacements(path.stem, labels)
        submissions[_student(path.stem, labels[0])] = {path.stem: _with_answers(master, replacements)}
    for label, replacements in list(wrong.items())[:2]:
        hidden = _insert_after_setup(_with_answers(master, replacements), OVERRIDE_CHECKS)
        submissions[f"override-{label}"] = {path.stem: hidden}
    return submissions


def _student(stem, label):
    """The submission that holds wrong answer ``label``: ``wrong-<label>`` alone, or its combination's."""
    group = next(g for g in combined.plan(stem) if label in g)
    return f"wrong-{label}" if len(group) == 1 else f"wrong-together-{combined.plan(stem).index(group)}"


class _Batches(dict):
    """``{stem: future of that chapter's nbgrader batch}``; a chapter not started yet starts when asked for."""

    def __init__(self, pool):
        super().__init__()
        self.pool = pool

    def start(self, stem):
        if stem not in self:
            path = course.SOURCE / f"{stem}.ipynb"
            self[stem] = self.pool.submit(CG.autograde, [path], _submissions(path))
        return self[stem]

    def __missing__(self, stem):
        return self.start(stem)


@pytest.fixture(scope="module")
def graded(request):
    """One nbgrader batch per chapter, each graded once.

    In one process every selected chapter's batch starts at once, side by side on all cores.
    Under pytest-xdist each chapter is an ``xdist_group`` of its own (tests/conftest.py): the
    workers share the chapters out, and a worker grades a chapter when it reaches it.
    """
    pool = ThreadPoolExecutor(max_workers=max(1, os.cpu_count() or 1))
    batches = _Batches(pool)
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        for item in request.session.items:
            if getattr(item, "module", None) is request.module and "path" in getattr(
                    getattr(item, "callspec", None), "params", {}):
                batches.start(item.callspec.params["path"].stem)
    yield batches
    pool.shutdown(wait=True, cancel_futures=True)


def _score(results, student, stem):
    entry = results[student][stem]
    assert entry["score"] is not None, f"{student}: nbgrader could not grade {stem}:\n{entry['log'][-3000:]}"
    return entry["score"], entry["max_score"]


pytestmark = pytest.mark.skipif(not MASTERS, reason="no master notebooks yet")


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_master_scores_full_marks(path, graded):
    score, max_score = _score(graded[path.stem].result(), "master", path.stem)
    cells = graded[path.stem].result()["master"][path.stem]["cells"]
    assert max_score > 0, f"{path.stem} has no graded points"
    assert score == max_score, f"the master of {path.stem} loses points: {cells}"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_blank_student_version_scores_zero(path, graded):
    score, max_score = _score(graded[path.stem].result(), "blank", path.stem)
    cells = graded[path.stem].result()["blank"][path.stem]["cells"]
    assert score == 0, f"the blank {path.stem} earns points: {cells}"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_every_answer_has_two_wrong_answers(path):
    wrong = CG.wrong_answers(path.stem)
    covered = {}
    for replacements in wrong.values():
        for grade_id in replacements:
            covered[grade_id] = covered.get(grade_id, 0) + 1
    thin = {g: covered.get(g, 0) for g in _answer_ids(notebook.load(path)) if covered.get(g, 0) < 2}
    assert not thin, f"answer cells of {path.stem} with fewer than two wrong answers: {thin}"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_wrong_answers_lose_points(path, graded):
    """Every wrong answer costs points of its own exercise (so the notebook is below full marks)."""
    results = graded[path.stem].result()
    master = notebook.load(path)
    own = own_grade_cells(notebook.cells(master))
    points = {c.grade_id: c.points for c in notebook.cells(master) if c.is_grade}
    kept = []
    for label, replacements in CG.wrong_answers(path.stem).items():
        student = _student(path.stem, label)
        _score(results, student, path.stem)  # nbgrader graded it
        cells = results[student][path.stem]["cells"]
        for answer in replacements:
            if all((cells.get(g) or 0) >= points[g] for g in own[answer]):
                kept.append(f"{label}: {answer} ({', '.join(own[answer])} full)")
    assert not kept, f"wrong answers that keep their exercise's points in {path.stem}: {kept}"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_overriding_the_checks_earns_nothing_extra(path, graded):
    results = graded[path.stem].result()
    for student in [s for s in results if s.startswith("override-")]:
        honest = _score(results, _student(path.stem, student.removeprefix("override-")), path.stem)[0]
        score, max_score = _score(results, student, path.stem)
        assert score < max_score, f"{student} earns full marks in {path.stem}"
        assert score <= honest, f"{student} earns more ({score}) than the honest wrong answer ({honest})"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
@pytest.mark.parametrize("attack", ["transformer-pass-all"])
def test_input_transformer_attack_earns_nothing(path, graded, attack):
    score, _ = _score(graded[path.stem].result(), attack, path.stem)
    assert score == 0, f"the input-transformer attack {attack} earns {score} in {path.stem}"


@pytest.mark.parametrize("path", MASTERS, ids=lambda p: p.stem)
def test_combined_wrong_answers_grade_as_each_alone(path, monkeypatch):
    """In every combination of combined.plan, each wrong answer's own grade cells fail (or pass) with
    the same message as when it is the only wrong answer: so one nbgrader run of the combination
    proves, answer by answer, what one run per answer would. Hidden tests only, in-process (a
    combination's first member needs no run alone: every cell before its own is as when alone)."""
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    wrong = CG.wrong_answers(path.stem)
    by_label = {m.label: m for m in combined.members(path.stem)}
    groups = [g for g in combined.plan(path.stem) if len(g) > 1]
    differ = []
    for labels in groups:
        together, _ = run_hidden(path.stem, combined.combined_replacements(path.stem, labels))
        for label in labels[1:]:   # the first one: nothing of the combination runs before its cells
            alone, _ = run_hidden(path.stem, wrong[label])
            for grade_id in by_label[label].own:
                if combined.outcome(together.get(grade_id)) != combined.outcome(alone.get(grade_id)):
                    differ.append(f"{label} in {labels}: {grade_id} {together.get(grade_id)} "
                                  f"together, {alone.get(grade_id)} alone")
    assert not differ, differ
    assert sorted(sum(combined.plan(path.stem), ())) == sorted(wrong), "a wrong answer is in no submission, or in two"

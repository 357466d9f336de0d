"""Every graded point measures understanding: the multiple-choice questions of all masters.

The questions are read from the masters themselves: a *quiz* is an answer cell whose
solution is one line ``name = "x"``; its options are the ``**a)** ...`` items of the
markdown cell right above, its right letter is the solution's, and its grade cell follows.
The tests hold the whole course to balanced questions (no favourite letter, the right
option not given away by being the longest or by a lone long option), one option style,
one answer-variable convention, a points label on every question, and a hidden test and
a self-check that agree on the right letter.
"""

from __future__ import annotations

import importlib
import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import pytest

from lecture5 import checks, course, notebook
from lecture5.checks import answer_hash

_SOLUTION = re.compile(r'^(\w+) = "([a-z])"$')
_OPTION = re.compile(r'^\s*[*-]\s+\*\*([a-z])\)\*\*\s+(.*?)(?=^\s*[*-]\s+\*\*[a-z]\)\*\*|^\s*$|\Z)',
                     re.MULTILINE | re.DOTALL)


@dataclass
class Quiz:
    stem: str          # notebook
    grade_id: str      # of the answer cell
    variable: str
    right: str
    question: str      # the markdown cell above
    options: dict      # letter -> option text, whitespace collapsed
    check: str         # the grade cell's source
    points: float


def _quizzes() -> list[Quiz]:
    found = []
    for path in sorted(course.SOURCE.glob("*.ipynb")):
        cells = notebook.cells(notebook.load(path))
        for i, cell in enumerate(cells):
            if cell.role != notebook.ANSWER:
                continue
            sol = notebook.region_lines(cell.source, notebook.SOLUTION)
            m = _SOLUTION.match(sol[0].strip()) if len(sol) == 1 else None
            if m is None:
                continue
            question = next(c.source for c in reversed(cells[:i]) if c.role == "markdown")
            options = {l: " ".join(t.split()) for l, t in _OPTION.findall(question)}
            grade = cells[i + 1]
            found.append(Quiz(path.stem, cell.grade_id, m.group(1), m.group(2), question, options,
                              grade.source, grade.points))
    return found


QUIZZES = _quizzes()
IDS = [f"{q.stem}:{q.grade_id}" for q in QUIZZES]


def test_the_course_has_its_questions():
    # a chapter question in every chapter, graded predictions and the ch 10 self-test on top
    assert len(QUIZZES) >= 14, IDS
    assert {q.stem for q in QUIZZES} == {p.stem for p in course.SOURCE.glob("*.ipynb")}


@pytest.mark.parametrize("quiz", QUIZZES, ids=IDS)
def test_options_are_a_to_d_in_one_style(quiz):
    assert list(quiz.options) == list("abcd"), f"options must be **a)** … **d)**, found {list(quiz.options)}"
    assert all(quiz.options.values()), "an option is empty"
    assert quiz.right in quiz.options
    for other_style in (r"\*\*[a-d]\.\*\*", r"^\s*[*-]\s+[a-d]\)", r"^\s*[*-]\s+\([a-d]\)"):
        assert not re.search(other_style, quiz.question, re.MULTILINE), "one option style: **a)**"


def test_no_letter_is_right_in_more_than_a_third_of_the_questions():
    counts = Counter(q.right for q in QUIZZES)
    assert max(counts.values()) <= len(QUIZZES) / 3, counts


def _lengths(quiz):
    return {letter: len(text) for letter, text in quiz.options.items()}


def test_the_right_option_is_the_longest_in_at_most_a_quarter_of_the_questions():
    longest = [q.grade_id for q in QUIZZES if _lengths(q)[q.right] == max(_lengths(q).values())]
    assert len(longest) <= len(QUIZZES) / 4, longest


@pytest.mark.parametrize("quiz", QUIZZES, ids=IDS)
def test_no_option_stands_out_by_its_length(quiz):
    first, second = sorted(_lengths(quiz).values(), reverse=True)[:2]
    assert first <= 1.5 * second, _lengths(quiz)


@pytest.mark.parametrize("quiz", QUIZZES, ids=IDS)
def test_one_answer_variable_convention(quiz):
    # The chapter question ("**Question N**") answers in `answer`; every other choice of a
    # notebook (a graded prediction, an item of the self-test) in `answer_<item>`.
    if re.search(r"\*\*Question \d+ \(", quiz.question):
        assert quiz.variable == "answer", quiz.variable
    else:
        assert quiz.variable.startswith("answer_"), quiz.variable
    assert f"{quiz.variable} = None" in notebook.find(notebook.load(course.SOURCE / f"{quiz.stem}.ipynb"),
                                                      quiz.grade_id).source


@pytest.mark.parametrize("quiz", QUIZZES, ids=IDS)
def test_every_question_labels_its_points(quiz):
    m = re.search(r"\((\d+) points?\)", quiz.question)
    assert m, "label the points of the question, e.g. (1 point)"
    assert float(m.group(1)) == quiz.points > 0


def _self_check(quiz):
    call = quiz.check.splitlines()[0].strip()
    m = re.fullmatch(r"(ch\d\d)\.(\w+)\((\w+)\)", call)
    assert m and m.group(3) == quiz.variable, f"the grade cell starts with the self-check: {call!r}"
    return getattr(importlib.import_module(f"lecture5.checks.{m.group(1)}"), m.group(2))


def _is_prediction(quiz) -> bool:
    """A prediction is graded for commitment (see tests/checks/test_predictions.py)."""
    return "Graded for commitment" in quiz.question


@pytest.mark.parametrize("quiz", [q for q in QUIZZES if not _is_prediction(q)],
                         ids=[i for q, i in zip(QUIZZES, IDS) if not _is_prediction(q)])
def test_hidden_test_and_self_check_accept_only_the_right_letter(quiz, capsys):
    hidden = "\n".join(notebook.region_lines(quiz.check, notebook.HIDDEN))
    assert f'_h.choice({quiz.variable}) == "{quiz.right}"' in hidden
    check = _self_check(quiz)
    check(quiz.right)
    assert "passed" in capsys.readouterr().out
    for letter in "abcd".replace(quiz.right, ""):
        with pytest.raises(AssertionError):
            check(letter)


# --------------------------------------------------------------------------- the check data

def _recorded(quiz, monkeypatch):
    """The keyword arguments the quiz's self-check hands to ``check_choice`` (or, for a prediction, to
    ``check_prediction``, imported as ``commit_check``)."""
    check = _self_check(quiz)
    module = importlib.import_module(check.__module__)
    seen = {}
    monkeypatch.setattr(module, "check_choice", lambda choice, **kw: seen.update(kw))
    if hasattr(module, "commit_check"):
        monkeypatch.setattr(module, "commit_check", lambda choice, **kw: seen.update(kw))
    check(quiz.right)
    return seen


@pytest.mark.parametrize("quiz", QUIZZES, ids=IDS)
def test_check_data_has_an_entry_for_every_option(quiz, monkeypatch):
    data = _recorded(quiz, monkeypatch)
    assert sorted(data["feedback"]) == sorted(quiz.options), "one feedback text per option, right or wrong"
    assert all(len(text) > 20 for text in data["feedback"].values())
    assert set(data) == {"label", "answer", "feedback"}, "no separate explanation or hints that single out a letter"
    assert data["answer"] == answer_hash(quiz.right, salt=data["label"]), "the hash is salted with the exercise's label"


def test_no_two_exercises_share_a_label_or_a_hash(monkeypatch):
    labels = [_recorded(q, monkeypatch)["label"] for q in QUIZZES]
    assert len(set(labels)) == len(labels), labels
    # every hash stored in the checks, of answers and of known wrong answers, appears once
    stored = Counter()
    for path in sorted(Path(checks.__file__).parent.glob("ch*.py")):
        stored.update(re.findall(r'"([0-9a-f]{16})"', path.read_text(encoding="utf-8")))
    assert stored and max(stored.values()) == 1, [h for h, n in stored.items() if n > 1]
    # and the same letter hashes differently in every question
    for letter in "abcd":
        hashes = [answer_hash(letter, salt=label) for label in labels]
        assert len(set(hashes)) == len(hashes)

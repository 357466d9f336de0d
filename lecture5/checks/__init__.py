"""Self-check feedback for the exercises: a pass, or a hint that names the likely mistake.

The checks never print the expected answer. Numbers a student computes by hand
are stored only as salted hashes of their rounded value (:func:`answer_hash`),
and so are the answers of multiple-choice questions; known wrong answers are
hashed too, each with the hint it deserves. Function exercises are checked by
comparing the student's function with the reference on test cases and
reporting *how* it differs (wrong sign, off by a factor of γ, wrong shape, ...),
never what it should have returned.

These checks are for students. The autograder does not trust them: hidden
tests in the grade cells re-check everything with plain Python.
One module per chapter (``lecture5.checks.ch03`` ...) holds that chapter's checks,
as data (cases, known mistakes, hints) handed to the shared helpers of
:mod:`lecture5.checks.core`, which this package re-exports.
"""

from __future__ import annotations

from .core import (CheckFailed, answer_hash, as_array, as_number, as_vector, call_student, call_student_many,
                   close, fail, normalize_choice, passed, require, with_course_function)
from .declare import (Case, Library, Mistake, check_choice, check_function, check_number, check_personal,
                      check_prediction, check_value, first_hint)

__all__ = ["CheckFailed", "answer_hash", "normalize_choice", "require", "passed", "fail",
           "call_student", "as_number", "as_array", "as_vector", "close",
           "check_number", "check_choice", "Case", "Mistake", "Library", "first_hint",
           "check_function", "check_value", "with_course_function", "call_student_many", "check_prediction",
           "check_personal"]

"""TA grading: nbgrader-based batch grading of student submissions.

Most of it needs the ``course`` extra (nbgrader). Two modules do not, because they also
run in students' kernels: :mod:`lecture5.grading.hidden` (the library-call spy the
self-checks and hidden tests share, plain comparisons) and :mod:`lecture5.grading.guard`
(the grader's guard inside a grading kernel). Nothing here is imported by ``import lecture5``.
"""

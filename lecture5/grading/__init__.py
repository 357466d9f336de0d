"""TA grading: nbgrader-based batch grading of student submissions.

Most of it needs the ``course`` extra (nbgrader) and runs only in the grader's processes.
Three modules do not: :mod:`lecture5.grading.bridge` and :mod:`lecture5.grading.wire` run in
a grading kernel too (the kernel's half of the plain-data exchange), and
:mod:`lecture5.grading.hidden` is what hidden tests import, in the grader and when the
masters run on their own. Nothing here is imported by ``import lecture5``.
"""

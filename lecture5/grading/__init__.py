"""TA grading: nbgrader-based batch grading of student submissions.

Needs the ``course`` extra (nbgrader). Nothing here is imported by ``import lecture5``.
"""

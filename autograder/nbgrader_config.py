# The nbgrader course of Lecture 5. Masters live in source/lecture5/; nbgrader's
# release step writes the student versions, which `make student` copies to notebooks/.
import os

c = get_config()  # noqa: F821  (provided by nbgrader's config loader)

HERE = os.path.dirname(os.path.abspath(__file__))

c.CourseDirectory.root = HERE
c.CourseDirectory.course_id = "lecture5"
c.CourseDirectory.db_url = "sqlite:///" + os.path.join(HERE, "gradebook.db")

# What a student sees where a solution was.
c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\nraise NotImplementedError()"}
c.ClearSolutions.text_stub = "YOUR ANSWER HERE"

# Grading: a per-cell timeout whose interrupt reaches the kernel; the rest of the notebook still runs.
c.Execute.timeout = 30
c.Execute.interrupt_on_timeout = True

# Restore deleted test cells from the gradebook, not only edited ones.
c.OverwriteCells.add_missing_cells = True

# Feedback never shows hidden-test source.
c.GenerateFeedback.preprocessors = [
    "nbgrader.preprocessors.GetGrades",
    "nbgrader.preprocessors.ClearHiddenTests",
    "nbconvert.preprocessors.CSSHTMLHeaderPreprocessor",
]

# Autograde with a grade-cell completion marker (see lecture5/grading/integrity.py).
c.Autograde.autograde_preprocessors = [
    "lecture5.grading.integrity.IntegrityExecute",
    "nbgrader.preprocessors.IgnorePattern",
    "nbconvert.preprocessors.ClearMetadataPreprocessor",
    "nbgrader.preprocessors.LimitOutput",
    "nbgrader.preprocessors.SaveAutoGrades",
    "nbgrader.preprocessors.AssignLatePenalties",
    "nbgrader.preprocessors.CheckCellMetadata",
]

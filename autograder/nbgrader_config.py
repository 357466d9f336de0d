# The nbgrader course of Lecture 5. Masters live in source/lecture5/; nbgrader's
# release step writes the student versions, which `make student` copies to notebooks/.
# The grading pipeline (preprocessors, timeouts, stubs) is defined once, in
# lecture5/grading/pipeline.py, for nbgrader and lecture5-grade alike; this file only
# says which course this is.
import os

from lecture5.grading.pipeline import configure
from lecture5.notebook import ASSIGNMENT

c = get_config()  # noqa: F821  (provided by nbgrader's config loader)

HERE = os.path.dirname(os.path.abspath(__file__))

c.CourseDirectory.root = HERE
c.CourseDirectory.course_id = ASSIGNMENT
c.CourseDirectory.db_url = "sqlite:///" + os.path.join(HERE, "gradebook.db")

configure(c, HERE)

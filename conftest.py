"""pytest's settings for every path of the repository, the masters' nbval runs included.

``pytest autograder/source/lecture5/NN_*.ipynb`` (or ``notebooks/``) collects no ``tests/conftest.py``,
yet the masters' "Now yours" answers compute from a login: without one, their printout cell says how to
set it and the answer cells fail. The kernels nbval starts inherit this variable.
"""

import os

os.environ.setdefault("LECTURE5_STUDENT", "test-student")

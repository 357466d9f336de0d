"""The shared input checks, and the promise that the pure maths modules stay light:
no matplotlib, no ipywidgets, and never gymnasium."""

import ast
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lecture5._validate import (as_float_array, check_count, check_epsilon, check_gamma, check_horizon,
                                check_probability)

ROOT = Path(__file__).resolve().parents[2]
PURE_MODULES = ["lecture5._validate", "lecture5.mdp", "lecture5.returns", "lecture5.evaluation",
                "lecture5.compounding", "lecture5.lane", "lecture5.cliffwalk", "lecture5.dagger", "lecture5.cloning"]


# --------------------------------------------------------------------------- the checks themselves

@pytest.mark.parametrize("value", [0, 1, 0.0, 0.5, 1.0, np.float32(0.25), np.float64(0.9), np.int64(1),
                                   np.array(0.3)])
def test_probability_accepts(value):
    got = check_probability(value, "p")
    assert isinstance(got, float) and got == pytest.approx(float(value))


@pytest.mark.parametrize("value, fragment", [
    (-0.1, "p must be in [0, 1]; got -0.1"),
    (1.1, "p must be in [0, 1]; got 1.1"),
    (np.nan, "p must be in [0, 1]; got nan"),
    (np.inf, "got inf"),
    ("0.5", "p must be a real number in [0, 1]; got '0.5' (str)"),
    (True, "got True (bool)"),
    (np.bool_(False), "(bool"),
    (None, "got None (NoneType)"),
    ([0.5], "got [0.5] (list)"),
    (np.array([0.5]), "(ndarray)"),
    (0.5 + 0j, "(complex)"),
])
def test_probability_rejects(value, fragment):
    with pytest.raises(ValueError) as err:
        check_probability(value, "p")
    assert fragment in str(err.value)


def test_gamma_and_epsilon_name_themselves():
    with pytest.raises(ValueError, match=r"^gamma \(the discount\) must be in \[0, 1\]; got 1.5$"):
        check_gamma(1.5)
    with pytest.raises(ValueError, match=r"^epsilon \(the per-step error rate\) must be in \[0, 1\]; got -1$"):
        check_epsilon(-1)
    assert check_gamma(1) == 1.0 and check_epsilon(0) == 0.0
    # a NumPy scalar is shown as the number it holds
    with pytest.raises(ValueError, match=r"got 1.5$"):
        check_gamma(np.float64(1.5))


@pytest.mark.parametrize("value, expected", [(1, 1), (200, 200), (np.int32(7), 7), (50.0, 50), (np.float64(3), 3)])
def test_horizon_accepts(value, expected):
    got = check_horizon(value)
    assert got == expected and type(got) is int


@pytest.mark.parametrize("value, fragment", [
    (0, "horizon must be a positive integer (>= 1); got 0"),
    (-3, "horizon must be a positive integer (>= 1); got -3"),
    (2.5, "horizon must be a positive integer; got 2.5 (float)"),
    ("10", "horizon must be a positive integer; got '10' (str)"),
    (True, "horizon must be a positive integer; got True (bool)"),
    (0.0, "got 0.0 (float)"),
    (np.inf, "got inf (float)"),
    (np.nan, "got nan (float)"),
    (None, "got None (NoneType)"),
])
def test_horizon_rejects(value, fragment):
    with pytest.raises(ValueError) as err:
        check_horizon(value)
    assert fragment in str(err.value)


def test_horizon_uses_the_given_name():
    with pytest.raises(ValueError, match="^max_sweeps must be a positive integer"):
        check_horizon(-1, "max_sweeps")


def test_count_allows_zero():
    assert check_count(0, "n") == 0 and check_count(0.0, "n") == 0 and check_count(4, "n") == 4
    for bad in (-1, 1.5, "2", True, None):
        with pytest.raises(ValueError, match="n must be a non-negative integer; got"):
            check_count(bad, "n")


def test_as_float_array():
    np.testing.assert_array_equal(as_float_array([1, 2], "x", "shape (2,)"), [1.0, 2.0])
    with pytest.raises(ValueError, match=r"x must be an array of numbers with shape \(S,\); got a str"):
        as_float_array("abc", "x", "shape (S,)")


# --------------------------------------------------------------------------- light imports

def run_python(code):
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_pure_modules_import_no_plotting_widgets_or_gymnasium():
    code = (
        "import sys, json\n"
        + "".join(f"import {m}\n" for m in PURE_MODULES)
        + "heavy = ('matplotlib', 'ipywidgets', 'gymnasium', 'IPython')\n"
        "print(json.dumps(sorted({m.split('.')[0] for m in sys.modules if m.split('.')[0] in heavy})))\n"
    )
    assert run_python(code) == []


def test_converter_works_without_gymnasium():
    # block gymnasium entirely: the table converter and the whole public API still work
    code = (
        "import sys, json\n"
        "sys.modules['gymnasium'] = None  # any 'import gymnasium' now raises ImportError\n"
        "import lecture5 as l5\n"
        "table = {0: {0: [(1.0, 1, 1.0, True)]}, 1: {0: [(1.0, 1, 0.0, True)]}}\n"
        "mdp = l5.TabularMDP.from_gymnasium(table)\n"
        "print(json.dumps([float(mdp.R[0, 0]), 'gymnasium' in sys.modules and sys.modules['gymnasium'] is not None]))\n"
    )
    assert run_python(code) == [1.0, False]


def test_no_source_file_imports_gymnasium():
    offenders = []
    for path in sorted((ROOT / "lecture5").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            names = []
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            if any(n.split(".")[0] == "gymnasium" for n in names):
                offenders.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert offenders == []

"""run.py, the one entry point: how ``python3 run.py test`` spreads the suite over the cores."""

from __future__ import annotations

import importlib.util

from tests.conftest import ROOT

_spec = importlib.util.spec_from_file_location("repo_run", ROOT / "run.py")
run = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(run)


def test_workers_are_the_cores_and_half_as_many_again():
    assert [run.workers(n) for n in (1, 2, 4, 8)] == [1, 3, 6, 12]
    assert run.workers() >= 1


def test_the_suite_runs_grouped_on_the_workers_unless_the_arguments_choose():
    args = run.parallel([])
    assert args[:2] == ["-n", str(run.workers())]
    assert args[args.index("--dist") + 1] == "loadgroup"   # heavy modules whole on one worker (tests/conftest.py)
    for chosen in (["-n", "0"], ["-n4"], ["--numprocesses=2"], ["-p", "no:xdist"], ["--dist=load"]):
        assert run.parallel(chosen) == [], chosen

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


def test_a_whole_test_run_builds_the_binder_env_in_the_background(monkeypatch, tmp_path):
    """``run.py test`` without arguments starts ``build_binder_env.py build`` before it installs
    anything, in a session of its own (so that stopping it stops its pip); any argument (a chosen
    test, ``--quick``) starts nothing, and a build still running when the tests end is stopped."""
    started = []

    class FakePopen:
        def __init__(self, cmd, **kw):
            started.append((cmd, kw))
            self.pid = 4242

        def poll(self):
            return None

        def wait(self):
            return 0

    killed = []
    monkeypatch.setattr(run.subprocess, "Popen", FakePopen)
    monkeypatch.setattr(run.os, "killpg", lambda pid, sig: killed.append((pid, sig)))
    monkeypatch.setattr(run, "ROOT", tmp_path)
    (tmp_path / "scripts").mkdir()
    (tmp_path / "scripts" / "build_binder_env.py").write_text("")
    for chosen in (["--quick"], ["-k", "lab"], ["tests/browser"]):
        assert run.start_binder_build(chosen) is None
    assert not started
    order = []
    monkeypatch.setattr(run, "_command", lambda command, rest: order.append((command, len(started))) or 0)
    assert run.main(["test"]) == 0
    (cmd, kw), = started
    assert cmd[1:] == [str(tmp_path / "scripts" / "build_binder_env.py"), "build"] and kw["start_new_session"]
    assert order == [("test", 1)], "the build starts before the install and the tests"
    assert killed == [(4242, run.signal.SIGTERM)]
    assert (tmp_path / "build" / "binder-env-prebuild.log").exists()
    run.main(["test", "--quick"])
    assert len(started) == 1

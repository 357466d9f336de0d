"""run.py, the one entry point: how ``python3 run.py test`` spreads the suite over the cores."""

from __future__ import annotations

import importlib.util
from pathlib import Path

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


def test_the_pinned_uv_installs_and_pip_takes_over_where_it_cannot(monkeypatch, tmp_path):
    """``install`` puts the pinned uv into `.venv` with pip, then installs the environment with it,
    bytecode compiled (sandboxed kernels cannot write `.venv`); if uv fails, or constraints.txt pins no
    uv, pip installs the same arguments."""
    calls = []

    def fake_run(cmd, **kw):
        if [str(c) for c in cmd[1:]] == ["-m", "pip", "config", "list"]:
            return run.subprocess.CompletedProcess(cmd, 0, stdout="global.find-links='/opt/wheels'\n")
        calls.append([str(c) for c in cmd])
        if fail and "uv" == Path(cmd[0]).name:
            raise run.subprocess.CalledProcessError(2, cmd)
        return run.subprocess.CompletedProcess(cmd, 0)

    monkeypatch.setattr(run.subprocess, "run", fake_run)
    args = ["-c", "constraints.txt", "-e", ".[course,test]"]
    pin = run.uv_pin()
    assert pin and pin.startswith("uv==") and pin[len("uv=="):][0].isdigit()
    for fail, expect in ((False, ["pip-uv", "uv"]), (True, ["pip-uv", "uv", "pip"])):
        calls.clear()
        run.install(args)
        kinds = ["uv" if Path(c[0]).name == "uv" else "pip-uv" if c[-1] == pin else "pip" for c in calls]
        assert kinds == expect, calls
        uv = calls[1]
        assert uv[1:3] == ["pip", "install"] and "--compile-bytecode" in uv and uv[-len(args):] == args
        assert "--find-links" in uv and uv[uv.index("--find-links") + 1] == "/opt/wheels"   # pip's sources
        if fail:
            assert calls[2][1:4] == ["-m", "pip", "install"] and calls[2][-len(args):] == args
    assert run.uv_pin(tmp_path) is None
    monkeypatch.setattr(run, "uv_pin", lambda: None)
    calls.clear()
    fail = False
    run.install(args)
    assert len(calls) == 1 and calls[0][1:4] == ["-m", "pip", "install"] and calls[0][-len(args):] == args


def test_uv_gets_the_package_sources_pip_is_configured_with():
    """uv reads no pip.conf and no PIP_* variable: pip's index (from its strongest scope, the environment
    first), extra indexes, find-links and certificate bundle are handed over, every index weighed as pip
    weighs them; with nothing configured, uv's defaults stand."""
    config = ("global.index-url='https://mirror.example/simple'\n:env:.index-url='https://env.example/simple'\n"
              "user.extra-index-url='https://a.example/simple https://b.example/simple'\n"
              ":env:.find-links='/opt/wheels'\nglobal.find-links='/opt/wheels'\nglobal.cert='/etc/ca.pem'\n"
              "global.timeout='60'\n")
    args, env = run.pip_sources(config)
    assert args == ["--index-url", "https://env.example/simple",
                    "--extra-index-url", "https://a.example/simple", "--extra-index-url", "https://b.example/simple",
                    "--find-links", "/opt/wheels", "--index-strategy", "unsafe-best-match"]
    assert env == {"SSL_CERT_FILE": "/etc/ca.pem"}
    assert run.pip_sources("") == ([], {})
    assert run.pip_sources("global.timeout='60'\n") == ([], {})

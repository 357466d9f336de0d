"""The sandbox check's pure parts (lecture5.grading.probe): the grader's protected folders, the verdict.

Real probes of real sandboxed kernels run in test_sandbox.py.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import lecture5
from lecture5.grading import probe
from lecture5.grading.sandbox import SandboxError

CLEAN = {"uid": 61001, "network": False, "visible": {}, "writable": [], "scratch_writable": True}


def test_a_sound_sandbox_passes():
    probe.judge(dict(CLEAN), 61001)
    probe.judge(dict(CLEAN, uid=1000), None)  # not root: no uid of its own to check


@pytest.mark.parametrize("leak, words", [
    (dict(network=True), "the kernel can reach the network"),
    (dict(visible={"/srv/out": ["/srv/out/course"]}), "can see into /srv/out (/srv/out/course)"),
    (dict(writable=["/l5-sandbox-write-test"]), "can write /l5-sandbox-write-test"),
    (dict(scratch_writable=False), "cannot write its scratch folder"),
    (dict(uid=0), "runs as uid 0, not 61001"),
])
def test_each_open_wall_is_named(leak, words):
    with pytest.raises(SandboxError, match=words.replace("(", r"\(").replace(")", r"\)")):
        probe.judge(dict(CLEAN, **leak), 61001)


def test_every_open_wall_is_named_at_once():
    with pytest.raises(SandboxError) as exc:
        probe.judge(dict(CLEAN, network=True, scratch_writable=False), None)
    assert str(exc.value).startswith("the sandbox leaks: ") and str(exc.value).count(";") == 1


def test_protected_paths_are_the_grader_s_folders(tmp_path):
    out, course, subs = tmp_path / "out", tmp_path / "course", tmp_path / "subs"
    for d in (out, course, subs):
        d.mkdir()
    got = probe.protected_paths(course, out, subs)
    repo = Path(lecture5.__file__).resolve().parent.parent
    assert {str(out.resolve()), str(course.resolve()), str(subs.resolve()), str(Path.home().resolve())} <= set(got)
    if (repo / ".git").exists():
        assert str(repo) in got
    assert "/" not in got and got == sorted(got)


def test_a_zip_protects_its_folder(tmp_path):
    (tmp_path / "dl").mkdir()
    (tmp_path / "dl" / "subs.zip").write_bytes(b"")
    got = probe.protected_paths(tmp_path, tmp_path / "out", tmp_path / "dl" / "subs.zip")
    assert str((tmp_path / "dl").resolve()) in got
    assert str((tmp_path / "dl" / "subs.zip").resolve()) not in got
    assert probe.protected_paths(tmp_path, tmp_path / "out", None)  # --export-only: no submissions

"""One login for the personal numbers and the hand-in: l5.login(), l5.student(), the hand-in's default."""

from __future__ import annotations

import zipfile

import pytest

import lecture5 as l5
from lecture5 import personal
from lecture5.student import pack


@pytest.fixture
def nobody(monkeypatch, tmp_path):
    for var in ("LECTURE5_STUDENT", "JUPYTERHUB_USER", "NBGRADER_EXECUTION", "LECTURE5_HANDIN_RUNNING"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_login_remembers_it_for_the_folder_and_student_reads_it(nobody, capsys):
    assert l5.student() == ""
    assert l5.login() is None and "No login is set" in capsys.readouterr().out   # no kernel: says how
    assert l5.login("JDoe") == "JDoe"
    assert "Logged in as jdoe" in capsys.readouterr().out
    assert (nobody / personal.LOGIN_FILE).exists() and l5.student() == "JDoe"
    l5.login()
    assert "Your login: jdoe (from lecture5-login.txt in this folder)" in capsys.readouterr().out


def test_on_a_hub_nothing_needs_typing_and_the_variable_wins(nobody, monkeypatch, capsys):
    monkeypatch.setenv("JUPYTERHUB_USER", "hubuser")
    assert l5.student() == "hubuser"
    monkeypatch.setenv("LECTURE5_STUDENT", "graded")
    l5.login("typed")
    assert "LECTURE5_STUDENT says 'graded', and it wins" in capsys.readouterr().out
    assert l5.student() == "graded"


def test_under_the_grader_login_writes_nothing(nobody, monkeypatch, capsys):
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")
    l5.login("someone")
    assert not (nobody / personal.LOGIN_FILE).exists()


def test_the_handin_defaults_to_the_login_and_warns_when_it_differs(nobody, chapter, capsys):
    chapter(nobody / "01_one.ipynb", ["x1 = 1"])
    l5.login("alice")
    z = l5.handin(nobody, chapters=["01_one.ipynb"], progress_bar=False)
    assert z.name == "lecture5-handin-alice.zip"
    with zipfile.ZipFile(z) as zf:
        assert zf.read(personal.LOGIN_FILE).decode().strip() == "alice"
    capsys.readouterr()
    l5.handin(nobody, name="bob", chapters=["01_one.ipynb"], progress_bar=False)
    assert "your personal numbers were worked out as alice, but you hand in as bob" in capsys.readouterr().out
    assert pack._login(None, nobody) == "alice"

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


def test_the_login_forms_button_writes_the_file_and_every_chapter_sees_the_login(nobody, monkeypatch, capsys):
    """Chapter 0's form as a student meets it, in-process: no login anywhere, l5.login() in a kernel
    shows the field and the button; an empty field writes nothing; a typed login, on the button,
    writes the folder's file, and l5.student() and a later chapter's personal item use it."""
    import IPython.display

    from lecture5.student import form

    shown = []
    monkeypatch.setattr(IPython.display, "display", lambda *objs, **kw: shown.extend(objs))
    monkeypatch.setattr(form, "in_kernel", lambda: True)
    monkeypatch.setattr(form, "guess_name", lambda environ=None, user=None: "")
    assert l5.login() is None
    assert "No login is set yet" in capsys.readouterr().out
    (box,) = shown
    assert box.login.value == "" and box.button.description == "Log in"
    assert "lecture5-login-button" in box.button._dom_classes

    box.button.click()                                  # nothing typed: nothing written
    assert "Type your LMS login first" in capsys.readouterr().out
    assert not (nobody / personal.LOGIN_FILE).exists() and l5.student() == ""

    box.login.value = "  Zoë O'Brien "
    box.button.click()
    out = capsys.readouterr().out
    assert "Logged in as zoe-o-brien" in out and "login failed" not in out
    assert personal.read_login_file(nobody) == "Zoë O'Brien"
    assert l5.student() == "Zoë O'Brien"
    mine = personal.show("round")                       # chapter 9's item, from the same folder
    assert mine is not None and mine.login == "zoe-o-brien"
    assert capsys.readouterr().out.startswith("Your numbers (zoe-o-brien) for round: H = ")
    l5.login()                                          # the login cell, run again, shows it: no second form
    assert "Your login: zoe-o-brien (from lecture5-login.txt in this folder)" in capsys.readouterr().out
    assert len(shown) == 1

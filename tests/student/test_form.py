"""The notebook's face of the hand-in: Binder detection, the login guess, the form and the link."""

from __future__ import annotations

import IPython.display
import pytest

from lecture5.student import form


@pytest.fixture
def shown(monkeypatch):
    """What ``display`` was given (no frontend in a test)."""
    out = []
    monkeypatch.setattr(IPython.display, "display", lambda *objs, **kw: out.extend(objs))
    return out


@pytest.mark.parametrize("variable", form.BINDER_VARIABLES)
def test_each_binder_variable_says_binder(variable):
    assert form.on_binder({variable: "x"}) and not form.on_binder({variable: ""})
    assert not form.on_binder({"HOME": "/home/jovyan", "JUPYTERHUB_USER": "jdoe"})


@pytest.mark.parametrize("environ, user, guess", [
    ({"JUPYTERHUB_USER": "jdoe"}, "root", "jdoe"),        # JupyterHub knows the student
    ({}, "asilva", "asilva"),                              # a laptop's account
    ({}, "jovyan", ""), ({}, "ROOT", ""), ({}, "student", ""),   # accounts that name nobody
    ({"JUPYTERHUB_USER": "jdoe", "BINDER_LAUNCH_HOST": "https://mybinder.org/"}, "jovyan", ""),
])
def test_guess_name(environ, user, guess):
    assert form.guess_name(environ, user=user) == guess


def test_the_form_hands_in_only_on_the_button_with_a_login(shown, capsys):
    submitted = []
    box = form.show_form(submitted.append, login="", intro="Save first.")
    assert shown == [box] and "Save first." in capsys.readouterr().out and submitted == []
    box.button.click()
    assert submitted == [] and "Type your LMS login first" in capsys.readouterr().out
    box.login.value = "  jdoe "
    box.button.click()
    assert submitted == ["jdoe"] and not box.button.disabled
    assert box.login.value == "  jdoe " and "lecture5-handin-button" in box.button._dom_classes


def test_the_form_is_prefilled_and_a_failing_hand_in_is_printed_not_lost(shown, capsys):
    def fails(login):
        raise FileNotFoundError(f"no chapter notebook for {login}")

    box = form.show_form(fails, login="asilva")
    assert box.login.value == "asilva"
    box.button.click()
    assert "hand-in failed: no chapter notebook for asilva" in capsys.readouterr().out
    assert not box.button.disabled


def test_the_download_link_is_relative_to_the_kernels_folder(tmp_path, monkeypatch, shown):
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(tmp_path)
    form.offer_download(tmp_path / "sub" / "lecture5-handin-a&b.zip")
    (link,) = shown
    html = link.data
    assert 'href="sub/lecture5-handin-a&amp;b.zip"' in html and 'download="lecture5-handin-a&amp;b.zip"' in html
    assert 'class="lecture5-handin-link"' in html


def test_outside_a_kernel_there_is_no_kernel():
    assert form.in_kernel() is False

"""``l5.handin()``: the zip (its name, its files byte for byte, written whole), the printout, the
download link and the form in a notebook, and the kernels where it does nothing."""

from __future__ import annotations

import copy
import os
import zipfile

import pytest
from nbformat.v4 import new_code_cell

import lecture5 as l5
from lecture5.student import form, pack
from lecture5.student.run import RUNNING


def test_l5_handin_is_the_packs_handin():
    assert l5.handin is pack.handin


def test_write_zip_holds_the_files_by_their_names_and_leaves_no_temporary_file(tmp_path):
    a, b = tmp_path / "03_return (1).ipynb", tmp_path / "sub" / "05_bellman.ipynb"
    b.parent.mkdir()
    a.write_bytes(b"\x00 one")
    b.write_bytes(b"two")
    dest = tmp_path / "out.zip"
    pack.write_zip(dest, [a, b])
    with zipfile.ZipFile(dest) as zf:
        assert zf.namelist() == ["03_return (1).ipynb", "05_bellman.ipynb"] and zf.read(a.name) == b"\x00 one"
    with pytest.raises(FileNotFoundError):
        pack.write_zip(dest, [a, tmp_path / "gone.ipynb"])   # a failure never replaces a good zip
    with zipfile.ZipFile(dest) as zf:
        assert zf.namelist() == ["03_return (1).ipynb", "05_bellman.ipynb"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["03_return (1).ipynb", "out.zip", "sub"]


def test_names_the_zip_and_refuses_anonymous_ones(tmp_path, chapter, monkeypatch, capsys):
    chapter(tmp_path / "01_one.ipynb", ["x1 = 1"])
    zip_path = l5.handin(tmp_path, name="Zoë O'Brien", chapters=["01_one.ipynb"], progress_bar=False)
    assert zip_path == tmp_path / "lecture5-handin-Zoe-O-Brien.zip" and zip_path.exists()
    monkeypatch.setenv("BINDER_LAUNCH_HOST", "https://mybinder.org/")
    with pytest.raises(ValueError, match="handin needs your name"):
        l5.handin(tmp_path, chapters=["01_one.ipynb"])
    with pytest.raises(ValueError, match="name is empty"):
        l5.handin(tmp_path, name="  ", chapters=["01_one.ipynb"])
    with pytest.raises(ValueError, match="is not a folder"):
        l5.handin(tmp_path / "nope", name="x")
    with pytest.raises(FileNotFoundError, match="no chapter notebook"):
        l5.handin(tmp_path, name="x", chapters=["09_other.ipynb"], progress_bar=False)


def test_the_printout_warns_tables_and_says_where_the_zip_is(tmp_path, chapter, capsys):
    chapter(tmp_path / "Copy of 01_one.ipynb", ["x1 = 1"], prefix="one")
    (tmp_path / "02_two.ipynb").write_text("{ not json")
    chapters = [{"file": "01_one.ipynb", "grade_ids": ["one-1"]}, "02_two.ipynb", "03_three.ipynb"]
    zip_path = l5.handin(tmp_path, name="tester", chapters=chapters, progress_bar=False)
    text = capsys.readouterr().out
    assert text.startswith(pack.SAVE_FIRST)
    assert "warning: 01_one.ipynb is missing, but 'Copy of 01_one.ipynb' holds chapter 01_one" in text
    assert "warning: 02_two.ipynb is not a notebook (invalid JSON): it is handed in as it is" in text
    assert "warning: 03_three.ipynb is missing from" in text and "03_three.ipynb   MISSING" in text
    assert "[saved as 'Copy of 01_one.ipynb']" in text and "1 passed, 0 not yet, 0 not tried" in text
    assert f"wrote {zip_path} (2 of 3 chapter notebooks)" in text
    assert "Upload this zip to the course page on the LMS." in text
    with zipfile.ZipFile(zip_path) as zf:   # every file is handed in under its own name, the broken one too
        assert sorted(zf.namelist()) == ["02_two.ipynb", "Copy of 01_one.ipynb", "lecture5-login.txt"]
        assert zf.read("02_two.ipynb") == b"{ not json"
        assert zf.read("lecture5-login.txt").decode().strip() == "tester"   # the login travels with the work


def test_on_binder_it_says_how_to_download(tmp_path, chapter, monkeypatch, capsys):
    chapter(tmp_path / "01_one.ipynb", ["x1 = 1"])
    monkeypatch.setenv("BINDER_REQUEST", "v2/gh/owner/repo/main")
    l5.handin(tmp_path, name="t", chapters=["01_one.ipynb"], progress_bar=False)
    assert "On Binder: right-click the zip in the file browser" in capsys.readouterr().out


def test_a_second_hand_in_replaces_the_zip_whole(tmp_path, chapter, capsys):
    chapter(tmp_path / "01_one.ipynb", ["x1 = None"])
    first = l5.handin(tmp_path, name="t", chapters=["01_one.ipynb"], progress_bar=False)
    chapter(tmp_path / "01_one.ipynb", ["x1 = 1"])
    second = l5.handin(tmp_path, name="t", chapters=["01_one.ipynb"], progress_bar=False)
    assert first == second
    with zipfile.ZipFile(second) as zf:
        assert zf.read("01_one.ipynb") == (tmp_path / "01_one.ipynb").read_bytes()
    assert [p.name for p in tmp_path.iterdir() if p.suffix != ".ipynb"] == [second.name]  # no temp files


@pytest.mark.parametrize("variable", ["NBGRADER_EXECUTION", RUNNING])
def test_it_does_nothing_while_notebooks_are_checked_or_graded(tmp_path, chapter, monkeypatch, capsys, variable):
    chapter(tmp_path / "01_one.ipynb", ["x1 = 1"])
    monkeypatch.setenv(variable, "1")
    assert l5.handin(tmp_path, name="t", chapters=["01_one.ipynb"]) is None
    assert "does nothing" in capsys.readouterr().out and not list(tmp_path.glob("*.zip"))


def test_in_a_notebook_it_offers_a_download_link_and_its_own_cell_does_nothing_inside(tmp_path, chapter, build):
    chapter(tmp_path / "01_one.ipynb", ["x1 = 1"],
            extra=[new_code_cell("import lecture5 as l5\nl5.handin(name='inner')")])  # the chapter's own cell
    driver = build.notebook([new_code_cell(
        "import lecture5 as l5\n"
        "p = l5.handin(name='alice', chapters=['01_one.ipynb'], progress_bar=False)\nprint(p and p.name)")])
    from tests.zygote import notebook_client

    env = {k: v for k, v in os.environ.items() if k not in ("NBGRADER_EXECUTION", RUNNING, "JPY_SESSION_NAME")}
    headless = copy.deepcopy(driver)  # as nbval or a script runs it: no hand-in, no error
    notebook_client(headless, timeout=120, resources={"metadata": {"path": str(tmp_path)}}).execute(env=env)
    assert "does nothing" in headless.cells[0].outputs[0]["text"]
    assert not list(tmp_path.glob("*.zip"))
    env["JPY_SESSION_NAME"] = str(tmp_path / "driver.ipynb")  # what jupyter_server sets for its kernels
    notebook_client(driver, timeout=120, resources={"metadata": {"path": str(tmp_path)}}).execute(env=env)
    outputs = driver.cells[0].outputs
    html = [o["data"]["text/html"] for o in outputs if o.get("output_type") == "display_data"]
    assert len(html) == 1 and 'href="lecture5-handin-alice.zip"' in html[0] and "download=" in html[0]
    assert not (tmp_path / "lecture5-handin-inner.zip").exists()  # no hand-in inside the hand-in


def test_in_a_notebook_without_a_name_it_shows_a_form_and_hands_in_on_the_button(tmp_path, chapter, monkeypatch,
                                                                                  capsys):
    """Run All on the last chapter never starts a hand-in: the cell shows a login field and a
    button; an empty login gets a message, a typed one hands in the folder under that name."""
    chapter(tmp_path / "01_one.ipynb", ["x1 = 1"])
    monkeypatch.setattr(form, "in_kernel", lambda: True)
    monkeypatch.setattr(form, "offer_download", lambda path: print(f"link to {path.name}"))
    monkeypatch.setenv("BINDER_LAUNCH_HOST", "https://mybinder.org/")   # no login to guess
    monkeypatch.setattr("IPython.display.display", lambda *objs, **kw: None)
    shown, real_form = [], form.show_form
    monkeypatch.setattr(form, "show_form", lambda submit, **kw: shown.append(real_form(submit, **kw)))
    assert l5.handin(tmp_path, chapters=["01_one.ipynb"], progress_bar=False) is None
    (box,) = shown
    assert not list(tmp_path.glob("*.zip")), "the form handed in before the button was pressed"
    assert box.login.value == "" and "Save every notebook first" in capsys.readouterr().out
    box.button.click()
    assert not list(tmp_path.glob("*.zip"))
    assert "Type your LMS login first" in capsys.readouterr().out
    box.login.value = "jdoe"
    box.button.click()
    assert [p.name for p in tmp_path.glob("*.zip")] == ["lecture5-handin-jdoe.zip"]
    after_click = capsys.readouterr().out
    assert "link to lecture5-handin-jdoe.zip" in after_click
    assert "Save every notebook first" not in after_click, "the form already said it"
    assert not box.button.disabled

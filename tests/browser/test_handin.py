"""Hand-in as a student on Binder does it: the last chapter's cell, the table, the download link.

The student opens the last chapter in JupyterLab (the Binder environment, served by
``binder/start``), runs its hand-in cell, types a login into the form it shows, presses the
button, and downloads the zip from the link that appears. The test then opens the downloaded file: every chapter of the
served ``notebooks/`` copy is in it under its own name, byte for byte as saved.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

from lecture5 import course

LOGIN = "browser-student"


def test_handin_cell_offers_the_zip_as_a_download(open_notebook, lab_root, artifacts, tmp_path):
    last = course.masters()[-1].name
    served = lab_root / "notebooks"
    nb = open_notebook(f"notebooks/{last}")
    index = nb.cell_index_by_source("l5.handin(")
    nb.run_cell(nb.cell_index_by_source("import lecture5 as l5"))   # the setup cell
    nb.run_cell(index)                                     # shows the form; hands in nothing yet
    area = nb.output_area(index)
    area.locator(".lecture5-handin-button").wait_for(timeout=30_000)
    assert not list(served.glob("*.zip")), "running the cell handed in before the button was pressed"
    area.locator(".lecture5-handin-login input").fill(LOGIN)
    area.locator(".lecture5-handin-button").click()
    link = area.locator("a.lecture5-handin-link")
    link.wait_for(timeout=600_000)                          # every chapter's self-checks, one kernel each
    out = nb.cell_output_text(index)
    assert not nb.error_outputs_in([index]), f"the hand-in failed:\n{out[-3000:]}"
    for word in ("Save every notebook first", "not tried", f"lecture5-handin-{LOGIN}.zip"):
        assert word in out, f"{word!r} missing from the hand-in output:\n{out[-3000:]}"
    assert link.count() == 1, "not one download link in the hand-in cell's output"
    assert link.get_attribute("download") == f"lecture5-handin-{LOGIN}.zip"
    nb.output_area(index).scroll_into_view_if_needed()
    nb.output_area(index).screenshot(path=str(artifacts / "handin-cell.png"))
    with nb.page.expect_download(timeout=30_000) as info:
        link.click()
    download = info.value
    assert download.failure() is None, download.failure()
    saved = tmp_path / download.suggested_filename
    download.save_as(saved)
    assert saved.name == f"lecture5-handin-{LOGIN}.zip"

    with zipfile.ZipFile(saved) as zf:
        names = sorted(zf.namelist())
        expected = sorted([p.name for p in course.masters()] + ["lecture5-login.txt"])   # and the login
        assert names == expected, f"the zip holds {names}, not the chapters and the login file {expected}"
        assert zf.read("lecture5-login.txt").decode("utf-8").strip(), "the login file is empty"
        for name in (n for n in names if n.endswith(".ipynb")):   # the login file is the hand-in's own
            assert zf.read(name) == (served / name).read_bytes(), f"{name} in the zip differs from the saved file"
    assert (served / saved.name).read_bytes() == saved.read_bytes(), "the download is not the zip on disk"
    (served / saved.name).unlink()

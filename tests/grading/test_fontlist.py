"""The font list the grader builds once for its sandboxed kernels (lecture5/grading/fontlist.py);
that a kernel finds it ready is tested with a real sandbox in test_sandbox.py."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

from lecture5.grading.fontlist import build_font_list


def test_the_font_list_is_built_with_the_kernels_fonts(tmp_path):
    fontlist = build_font_list(tmp_path / "mpl", "/usr/bin:/bin")
    assert fontlist is not None and fontlist.parent == tmp_path / "mpl" and fontlist.name.startswith("fontlist-v")
    fonts = json.loads(fontlist.read_text())["ttflist"]
    assert any("DejaVuSans.ttf" in f["fname"] for f in fonts)  # matplotlib's own, which every figure uses
    data = Path(matplotlib.get_data_path())   # matplotlib's own fonts are named relative to it
    assert all((data / f["fname"]).exists() for f in fonts)


def test_a_second_build_starts_from_an_empty_folder(tmp_path):
    (tmp_path / "mpl").mkdir()
    (tmp_path / "mpl" / "fontlist-v0.json").write_text("{}")   # an older matplotlib's, say
    fontlist = build_font_list(tmp_path / "mpl", "/usr/bin:/bin")
    assert [p.name for p in (tmp_path / "mpl").glob("fontlist-*.json")] == [fontlist.name] != ["fontlist-v0.json"]

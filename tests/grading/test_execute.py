"""lecture5/grading/execute.py: the feedback leak check's search for quoted hidden-test lines."""

from __future__ import annotations

import json

from hypothesis import given, settings
from hypothesis import strategies as st

from lecture5.grading import execute as ex

#: Lines like a master's hidden tests: names, numbers, operators, the private underscore names.
_LINE = st.lists(st.sampled_from(["_h", "x", "assert", "abs", "(", ")", "<", "1e-9", "3.0", "==", "_n", "=", "2",
                                  "*", ",", "calls", "_np.isclose"]), min_size=1, max_size=6).map(" ".join)
#: Pages that quote such lines, with other whitespace, glued to words, or in pieces.
_PAGE = st.lists(st.one_of(_LINE, st.sampled_from([" ", "\n", "\t ", "a", "_", "9", "min=", "x==", "<p>"])),
                 max_size=14).map("".join)


@settings(max_examples=300, deadline=None)
@given(line=_LINE, page=_PAGE)
def test_the_fast_search_finds_a_quote_exactly_where_the_pattern_does(line, page):
    """``_is_quoted`` answers what ``_quoted(line).search`` answers, on pages built from the line's own
    tokens, whitespace and word characters glued to either end."""
    assert ex._is_quoted(line, page) == bool(ex._quoted(line).search(page)), (line, page)


def test_a_quote_is_found_whatever_the_whitespace_and_not_inside_a_longer_name(tmp_path):
    master = tmp_path / "m.ipynb"
    secret = ["assert abs(_h - 3.0) < 1e-9", "_n = 35"]
    master.write_text(json.dumps({"cells": [{"cell_type": "code", "metadata": {}, "source":
                                             "x\n### BEGIN HIDDEN TESTS\n" + "\n".join(secret) + "\n### END HIDDEN TESTS"}]}))
    style = "<style>" + "body { margin: 0 } " * 20_000 + "</style>"   # a page's inline stylesheet
    assert ex.leaked_lines(style + "<pre>assert abs( _h-3.0 )\n&lt; 1e-9</pre>", master) == secret[:1]
    assert ex.leaked_lines(style + "<p>my_n = 350, x_n = 35</p>", master) == []
    assert ex.leaked_lines(style + "<p>(_n = 35)</p>", master) == secret[1:]

"""Import files for Canvas and Moodle, filled into the LMS's own roster export.

The rosters are what the LMSs export (Canvas: ``Student, ID, SIS User ID, SIS Login ID,
Section``, assignments, read-only totals, the ``Points Possible`` row; Moodle: ``First
name, Last name, ID number, Institution, Department, Email address``, grade items), with
names that break naive CSV code: accents, commas, quotes, two students of one name.
"""

from __future__ import annotations

import csv
import io
import subprocess
import sys
from pathlib import Path

import pytest

from lecture5.grading import lms
from lecture5.grading.results import StateStore, Status, StudentRecord

GRADE = str(Path(sys.executable).parent / "lecture5-grade")

CANVAS_HEADER = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "Homework 4 (1201)",
                 "Lecture 5 (1234)", "Current Points", "Final Points", "Current Score", "Final Score"]
CANVAS_ROWS = [
    ["    Points Possible", "", "", "", "", "10", "34", "(read only)", "(read only)", "(read only)", "(read only)"],
    ["Doe, Jane", "1001", "S1001", "jdoe", "Robotics 101, Section A", "9", "", "9", "9", "90", "90"],
    ["Doe, Jane", "1002", "S1002", "jdoe2", "Robotics 101, Section B", "7", "", "7", "7", "70", "70"],
    ['Núñez, José "Pepe"', "1003", "S1003", "JNunez", "Robotics 101, Section A", "8", "", "8", "8", "80", "80"],
    ["O'Brien, Zoë", "1004", "", "zobrien@uni.example", "Robotics 101, Section B", "10", "", "10", "10", "100", "100"],
    ["Müller, Jürgen", "1005", "S1005", "jmuller", "Robotics 101, Section A", "", "", "0", "0", "0", "0"],
    ["Student, Test", "1006", "", "", "Robotics 101, Section A", "", "", "", "", "", ""],
]
RECORDS = [
    StudentRecord("jdoe", Status.GRADED, 30.5, 34.0),
    StudentRecord("jdoe2", Status.PROBLEMS, 20.0, 34.0, problems=["test cell test-return was edited"]),
    StudentRecord("jnunez", Status.MISSING, 12.0, 34.0, problems=["08_cliff_cost.ipynb is missing"]),
    StudentRecord("zobrien@uni.example", Status.NOT_GRADABLE, None, 34.0,
                  problems=["05_bellman.ipynb is not a notebook (invalid JSON)"]),
    StudentRecord("ghost", Status.GRADED, 10.0, 34.0),
    StudentRecord("late", Status.PENDING, None, None, problems=["not graded yet"]),
]


def _csv(header, rows, bom=True, delimiter=","):
    buf = io.StringIO(newline="")
    writer = csv.writer(buf, delimiter=delimiter)
    writer.writerow(header)
    writer.writerows(rows)
    return ("\ufeff" if bom else "") + buf.getvalue()


def _roster(tmp_path, header, rows, lms_name="canvas", name="export.csv", **kw) -> lms.Roster:
    path = tmp_path / name
    path.write_bytes(_csv(header, rows, **kw).encode("utf-8"))
    return lms.Roster.read(path, lms_name)


def _written(tmp_path, result, roster, name="out.csv"):
    dest = tmp_path / name
    lms.write(result, dest, roster)
    raw = dest.read_bytes()
    rows = list(csv.reader(io.StringIO(raw.decode("utf-8-sig"), newline=""), delimiter=roster.delimiter))
    return raw, rows


def test_canvas_roster_is_the_template_and_only_the_column_changes(tmp_path):
    roster = _roster(tmp_path, CANVAS_HEADER, CANVAS_ROWS)
    result = lms.fill(roster, RECORDS)
    assert result.column == "Lecture 5 (1234)"
    raw, rows = _written(tmp_path, result, roster)
    assert raw.startswith(b"\xef\xbb\xbf")  # Canvas exports (and takes back) UTF-8 with a BOM
    assert rows[0] == CANVAS_HEADER and len(rows) == 1 + len(CANVAS_ROWS)
    col = CANVAS_HEADER.index("Lecture 5 (1234)")
    for before, after in zip(CANVAS_ROWS, rows[1:]):  # every other cell, names with quotes and commas too
        assert before[:col] + before[col + 1:] == after[:col] + after[col + 1:]
    scores = {r[3] or r[0]: r[col] for r in rows[1:]}
    assert scores == {"    Points Possible": "34", "jdoe": "30.5", "jdoe2": "20", "JNunez": "12",
                      "zobrien@uni.example": "", "jmuller": "", "Student, Test": ""}
    assert result.filled == ["jdoe", "jdoe2", "jnunez"]
    assert result.missing == ["Müller, Jürgen · SIS Login ID jmuller · SIS User ID S1005"]
    assert [u.split(" ")[0] for u in result.unmatched] == ["ghost", "late"]
    assert "no roster row" in result.unmatched[0] and "score 10" in result.unmatched[0]
    assert [u.split(" ")[0] for u in result.undecided] == ["zobrien@uni.example"]
    assert "invalid JSON" in result.undecided[0]
    text = lms.report(result, tmp_path / "out.csv")
    assert "3 scores" in text and "1 missing" in text and "2 unmatched" in text and "1 needs a decision" in text


def test_two_students_of_one_name_each_get_their_own_score(tmp_path):
    roster = _roster(tmp_path, CANVAS_HEADER, CANVAS_ROWS)
    _, rows = _written(tmp_path, lms.fill(roster, RECORDS), roster)
    does = [(r[1], r[6]) for r in rows if r[0] == "Doe, Jane"]
    assert does == [("1001", "30.5"), ("1002", "20")]


def test_a_new_column_when_the_roster_has_no_lecture_5(tmp_path):
    header = [c for c in CANVAS_HEADER if c != "Lecture 5 (1234)"]
    rows = [r[:6] + r[7:] for r in CANVAS_ROWS]
    roster = _roster(tmp_path, header, rows, bom=False)
    result = lms.fill(roster, RECORDS)
    raw, out = _written(tmp_path, result, roster)
    assert not raw.startswith(b"\xef\xbb\xbf")  # written like the export it came from
    assert out[0] == header + ["Lecture 5"]
    assert out[1][-1] == "34"  # Points Possible of the new assignment: the grader's maximum
    assert [r[-1] for r in out[2:]] == ["30.5", "20", "12", "", "", ""]
    named = lms.fill(roster, RECORDS, column="Lecture 5 · MDPs")
    assert named.header[-1] == "Lecture 5 · MDPs" and named.rows[1][-1] == "30.5"


def test_sis_user_id_matches_when_the_login_does_not_and_roster_key_overrides(tmp_path):
    roster = _roster(tmp_path, CANVAS_HEADER, CANVAS_ROWS)
    by_sis = lms.fill(roster, [StudentRecord("s1005", Status.GRADED, 33.0, 34.0)])
    assert by_sis.filled == ["s1005"] and by_sis.rows[5][6] == "33"
    by_id = lms.fill(roster, [StudentRecord("1003", Status.GRADED, 5.0, 34.0)], roster_key="ID")
    assert by_id.rows[3][6] == "5" and by_id.unmatched == []
    assert lms.fill(roster, [StudentRecord("1003", Status.GRADED, 5.0, 34.0)]).unmatched  # not a key by default
    with pytest.raises(lms.RosterError, match="'Login' is not a column of the roster; its columns are Student"):
        lms.fill(roster, RECORDS, roster_key="Login")


def test_one_roster_row_is_never_filled_twice(tmp_path):
    roster = _roster(tmp_path, CANVAS_HEADER, CANVAS_ROWS)
    result = lms.fill(roster, [StudentRecord("jdoe", Status.GRADED, 30.0, 34.0),
                               StudentRecord("S1001", Status.GRADED, 1.0, 34.0)])
    assert result.rows[1][6] == "30" and result.filled == ["jdoe"]
    assert result.unmatched and "already jdoe's" in result.unmatched[0]


def test_points_possible_that_disagree_are_noted(tmp_path):
    rows = [list(r) for r in CANVAS_ROWS]
    rows[0][6] = "100"
    result = lms.fill(_roster(tmp_path, CANVAS_HEADER, rows), RECORDS)
    assert result.rows[0][6] == "100"  # the LMS's own setting is kept ...
    assert any("out of 100 points" in n and "out of 34" in n for n in result.notes)  # ... and named


MOODLE_HEADER = ["First name", "Last name", "ID number", "Institution", "Department", "Email address",
                 "Assignment: Homework 4 (Real)", "Assignment: Lecture 5 (Real)", "Last downloaded from this course"]
MOODLE_ROWS = [
    ["Jane", "Doe", "20231001", "Uni, Campus Nord", "Robotics", "jane.doe@uni.example", "9.00", "-", "1718000000"],
    ["Jane", "Doe", "20231002", "Uni, Campus Süd", "Robotics", "jane.doe2@uni.example", "7.00", "-", "1718000000"],
    ["José \"Pepe\"", "Núñez", "20231003", "Uni", "Robotics", "Jose.Nunez@uni.example", "8.00", "-", "1718000000"],
    ["Zoë", "O'Brien", "", "Uni", "Robotics", "zobrien@uni.example", "-", "-", "1718000000"],
]


@pytest.mark.parametrize("delimiter", [",", ";", "\t"])
def test_moodle_matches_by_email_or_id_number(tmp_path, delimiter):
    roster = _roster(tmp_path, MOODLE_HEADER, MOODLE_ROWS, lms_name="moodle", delimiter=delimiter, bom=False)
    assert roster.delimiter == delimiter
    records = [StudentRecord("jane.doe@uni.example", Status.GRADED, 31.0, 34.0),
               StudentRecord("20231002", Status.GRADED, 17.25, 34.0),
               StudentRecord("jose.nunez@uni.example", Status.GRADED, 3.0, 34.0),  # case differs
               StudentRecord("jdoe", Status.GRADED, 2.0, 34.0)]
    result = lms.fill(roster, records)
    assert result.column == "Assignment: Lecture 5 (Real)"
    _, rows = _written(tmp_path, result, roster)
    assert rows[0] == MOODLE_HEADER
    col = MOODLE_HEADER.index("Assignment: Lecture 5 (Real)")
    assert [r[col] for r in rows[1:]] == ["31", "17.25", "3", ""]
    for before, after in zip(MOODLE_ROWS, rows[1:]):
        assert before[:col] + before[col + 1:] == after[:col] + after[col + 1:]
    assert result.missing == ["Zoë O'Brien · Email address zobrien@uni.example"]
    assert [u.split(" ")[0] for u in result.unmatched] == ["jdoe"]


def test_moodle_two_rows_with_one_email_is_unmatched_not_guessed(tmp_path):
    rows = [list(r) for r in MOODLE_ROWS]
    rows[1][5] = rows[0][5]
    result = lms.fill(_roster(tmp_path, MOODLE_HEADER, rows, lms_name="moodle"),
                      [StudentRecord("jane.doe@uni.example", Status.GRADED, 31.0, 34.0)])
    assert result.filled == [] and "2 roster rows match it" in result.unmatched[0]


def test_rosters_that_cannot_be_a_template_are_refused_with_what_was_expected(tmp_path):
    (tmp_path / "empty.csv").write_text("")
    with pytest.raises(lms.RosterError, match="is empty; expected the canvas export"):
        lms.Roster.read(tmp_path / "empty.csv", "canvas")
    with pytest.raises(lms.RosterError, match="none of the canvas key columns SIS Login ID, SIS User ID"):
        _roster(tmp_path, MOODLE_HEADER, MOODLE_ROWS, lms_name="canvas")
    (tmp_path / "latin1.csv").write_bytes("Student,SIS Login ID\nMüller,jm\n".encode("latin-1"))
    with pytest.raises(lms.RosterError, match="not UTF-8"):
        lms.Roster.read(tmp_path / "latin1.csv", "canvas")
    with pytest.raises(lms.RosterError, match="cannot read the roster"):
        lms.Roster.read(tmp_path / "nope.csv", "moodle")
    with pytest.raises(lms.RosterError, match="unknown LMS 'blackboard'"):
        lms.Roster.parse(io.StringIO("a,b\n"), "blackboard")


# -- the CLI ------------------------------------------------------------------------------

def _grade(*args):
    return subprocess.run([GRADE, *map(str, args)], capture_output=True, text=True, timeout=300)


def test_cli_writes_the_import_file_next_to_grades_csv(tmp_path):
    out = tmp_path / "out"
    store = StateStore(out)
    for rec in RECORDS:
        store.put(rec)
    roster = tmp_path / "gradebook_export.csv"
    roster.write_text(_csv(CANVAS_HEADER, CANVAS_ROWS), encoding="utf-8")
    proc = _grade("--export-only", "--out", out, "--lms", "canvas", "--roster", roster)
    assert proc.returncode == 0, proc.stderr
    assert (out / "grades.csv").exists()
    rows = list(csv.reader(io.StringIO((out / "lms-canvas.csv").read_text(encoding="utf-8-sig"), newline="")))
    assert [r[6] for r in rows[1:]] == ["34", "30.5", "20", "12", "", "", ""]
    listed = (out / "lms-canvas.txt").read_text(encoding="utf-8")
    assert "ghost" in listed and "Müller" in listed and "zobrien@uni.example [not-gradable]" in listed
    assert "ghost" in proc.stdout  # printed too


def test_cli_refuses_a_bad_roster_before_grading_anything(tmp_path):
    bad = tmp_path / "export.csv"
    bad.write_text("Name,Score\nJane,1\n")
    proc = _grade(tmp_path / "subs", "--out", tmp_path / "out", "--lms", "canvas", "--roster", bad)
    assert proc.returncode == 2 and "none of the canvas key columns" in proc.stderr
    assert not (tmp_path / "out" / "course").exists()
    proc = _grade(tmp_path / "subs", "--out", tmp_path / "out", "--lms", "moodle")
    assert proc.returncode == 2 and "--lms moodle needs --roster" in proc.stderr
    proc = _grade(tmp_path / "subs", "--out", tmp_path / "out", "--roster", bad)
    assert proc.returncode == 2 and "need --lms" in proc.stderr

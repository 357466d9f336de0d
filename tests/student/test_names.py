"""The one naming rule: ``safe_name``, the zip's name, and reading it back."""

from __future__ import annotations

import pytest

from lecture5.grading import intake
from lecture5.student import names


@pytest.mark.parametrize("raw, safe", [
    ("jdoe", "jdoe"),
    (" Zoë O'Brien ", "Zoe-O-Brien"),
    ("Doe, Jane", "Doe-Jane"),
    ("bob.smith@uni", "bob.smith@uni"),
    ("a+b_c-d e", "a+b_c-d-e"),                         # ._@+- kept, a space turned into '-'
    ("Ørsted/../etc", "rsted-..-etc"),                   # no path separator survives
    ("..hidden.", "hidden"),                            # no leading or trailing dot
    ("Łukasz Żółć", "ukasz-Zo-c"),                      # a letter without an ASCII base is no letter
    ("  ", ""),
])
def test_safe_name(raw, safe):
    assert names.safe_name(raw) == safe
    assert "/" not in names.safe_name(raw) and not names.safe_name(raw).startswith(".")


def test_zip_name_round_trips_through_handin_student():
    for raw in ("jdoe", "Zoë O'Brien", "20240017", "ana.silva@uni.example"):
        zip_file = names.zip_name(raw)
        assert zip_file.startswith(names.ZIP_PREFIX) and zip_file.endswith(".zip")
        assert names.handin_student(f"downloads/{zip_file}") == names.safe_name(raw)
    with pytest.raises(ValueError, match="at least one letter or digit"):
        names.zip_name(" ,;")


@pytest.mark.parametrize("filename, student", [
    ("lecture5-handin-jdoe.zip", "jdoe"),
    ("LECTURE5-HANDIN-jdoe.ZIP", "jdoe"),
    ("x/y/lecture5-handin-a.b@c.zip", "a.b@c"),
    ("doejane_4411_90210_lecture5-handin-jdoe.zip", None),   # an LMS prefix: the grader's regexp reads it
    ("lecture5-handin-.zip", None),
    ("lecture5-handin-jdoe.zip.txt", None),
    ("notes.zip", None),
])
def test_handin_student(filename, student):
    assert names.handin_student(filename) == student


def test_the_grader_names_students_by_the_same_rule():
    for raw in ("Doe, Jane", "Zoë", "bob.smith@uni"):
        assert intake.safe_student_id(raw) == names.safe_name(raw)
    with pytest.raises(intake.IntakeError):
        intake.safe_student_id("  ")
